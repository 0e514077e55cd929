/* A tiny C99 test harness for the C API tests: CHECK macros that count and
 * report failures without stopping, the helpers the tests share, and the
 * runner of the c_api.suite programs (the built-in walker, baked once). */
#ifndef GAIT_C_TEST_SUPPORT_H_
#define GAIT_C_TEST_SUPPORT_H_

#include <stddef.h>
#include <stdint.h>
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

#define PI_F 3.14159265358979f
#define MAX_JOINTS 256       /* the most joints a test's pose buffers hold */
#define DT (1.0f / 60.0f)    /* one tick (s) */

/* ---- the walker suite ------------------------------------------------------
 * Each c_api.suite program tests the built-in walker, baked once (the small
 * grid of small_walker_bake_desc) before its tests run. */

extern gait_asset* g_walker;
extern gait_asset_info g_info;     /* of g_walker */
extern gait_sample* g_samples;     /* every sample of g_walker */
extern int32_t g_sample_count;

typedef struct named_test {
  const char* name;
  void (*run)(void);
} named_test;

/* Bakes g_walker, runs the tests in order, frees; returns the exit code. */
int run_walker_suite(const char* program, const named_test* tests, size_t count);

/* ---- helpers -------------------------------------------------------------- */

/* Any non-NULL address: an output a failing call must leave alone. */
extern void* const kSentinel;

float wrap_angle(float a); /* to (-pi, pi] */

/* Default controller and path follower, or NULL. */
gait_controller* make_controller(const gait_asset* asset);
gait_path_follower* make_follower(void);
gait_controller_state get_state(const gait_controller* c);
/* One tick; 1 on success. */
int tick(gait_controller* c, float dt, float vx, float vz, float heading);

/* Everything a controller shows, to compare bit for bit. */
typedef struct snapshot {
  gait_controller_state state;
  gait_transform root;
  int32_t joints;
  gait_transform local[MAX_JOINTS];
  gait_mat4 model[MAX_JOINTS];
} snapshot;
void take_snapshot(const gait_controller* c, snapshot* s);
int same_snapshot(const snapshot* a, const snapshot* b);

/* model[j] = model[parent] * local[j]: the layouts (TRS, quaternion order,
 * column-major matrices) agree. */
void check_pose_consistent(const gait_controller* c);

/* file_size: bytes, or -1 when the file cannot be opened; write_file: 1
 * when all was written; tmp_path: `name` in this program's own scratch
 * folder under the build tree (GAIT_C_TEST_TMP). */
long file_size(const char* path);
int write_file(const char* path, const void* data, size_t size);
void tmp_path(char* out, size_t cap, const char* name);
/* The whole file in a malloc'ed buffer (no NUL after it), or NULL. */
unsigned char* read_file(const char* path, long* size);

/* The path of a clip in the test data ($GAIT_TEST_DATA or the folder beside
 * the project); 1 when it is there. Missing: a skip with a message, or a
 * failure under CI=true. */
int have_data(const char* rel, char* out, size_t cap);

/* Counting allocation hooks. */
typedef struct counting_allocator {
  long allocs;
  long frees;
  long fail_from; /* allocation number from which alloc returns NULL; 0 = never */
} counting_allocator;
void* counting_alloc(size_t size, void* user);
void counting_free(void* p, void* user);
gait_allocator hooks_of(counting_allocator* a);

/* A logger that counts messages per level and keeps the last. */
typedef struct log_capture {
  int count[3];
  char last[1024];
} log_capture;
gait_logger logger_of(log_capture* c);

/* Counts one check of a call that had to fail with `expected`: it returned
 * r, left its output alone (`output_untouched`) and said why in `message`;
 * otherwise reports `call` (`what`) at file:line. */
void check_failure(gait_result expected, gait_result r, int output_untouched, const char* message,
                   const char* call, const char* what, const char* file, int line);

/* A bake that must fail with `expected`, leaving its output alone. */
void expect_bake_failure(gait_result expected, const gait_asset_bake_desc* d, const char* what,
                         const char* file, int line);
#define EXPECT_BAKE_FAILURE(expected, desc, what) \
  expect_bake_failure(expected, desc, what, __FILE__, __LINE__)

#endif /* GAIT_C_TEST_SUPPORT_H_ */
