/* A tiny C99 test harness for the C API tests: CHECK macros that count and
 * report failures without stopping, and the helpers every test needs. */
#ifndef GAIT_C_TEST_SUPPORT_H_
#define GAIT_C_TEST_SUPPORT_H_

#include <stdio.h>

#include "gait.h"

extern int g_checks;
extern int g_failures;

#define CHECK(cond)                                                         \
  do {                                                                      \
    ++g_checks;                                                             \
    if (!(cond)) {                                                          \
      ++g_failures;                                                         \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                       \
  } while (0)

/* The call must return `expected`; on a mismatch the message is printed. */
#define CHECK_RESULT(expected, call)                                           \
  do {                                                                         \
    gait_result check_r_ = (call);                                             \
    ++g_checks;                                                                \
    if (check_r_ != (expected)) {                                              \
      ++g_failures;                                                            \
      fprintf(stderr, "%s:%d: %s\n  returned %s\n  expected %s\n", __FILE__,    \
              __LINE__, #call, gait_result_string(check_r_),                   \
              gait_result_string(expected));                                   \
    }                                                                          \
  } while (0)

/* An error buffer on the stack. */
typedef struct test_error {
  char text[1024];
  gait_error err;
} test_error;
void test_error_init(test_error* e);

/* Bakes the built-in walker on a small grid (9 turn x 9 stride x 5 facing x
 * 3 cadence, the full default ranges, no refinement): about a second. */
void small_walker_bake_desc(gait_asset_bake_desc* desc);

/* 1 when every float of the controller's pose, root and state is finite. */
int controller_outputs_finite(const gait_controller* controller);

/* Prints the summary; returns the process exit code. */
int test_summary(const char* name);

#endif /* GAIT_C_TEST_SUPPORT_H_ */
