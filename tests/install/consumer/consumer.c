/* Uses the installed C API: the header and the library must agree on the
 * version. Built three ways by the consumer project (gait::c, gait::c_static,
 * pkg-config); exit code 0 only if the checks hold. */
#include <gait.h>
#include <stdio.h>
#include <string.h>

int main(void) {
  const uint32_t v = gait_get_version();
  const char* ok = gait_result_string(GAIT_RESULT_OK);
  printf("consumer_c: library %u.%u.%u, header %s\n", (unsigned)(v >> 16),
         (unsigned)((v >> 8) & 0xffu), (unsigned)(v & 0xffu), GAIT_VERSION_STRING);
  if (v != GAIT_VERSION) {
    fprintf(stderr, "consumer_c: FAILED: gait_get_version() is 0x%06x, gait.h says 0x%06x\n",
            (unsigned)v, (unsigned)GAIT_VERSION);
    return 1;
  }
  if (ok == NULL || strstr(ok, "GAIT_RESULT_OK") == NULL) {
    fprintf(stderr, "consumer_c: FAILED: gait_result_string(GAIT_RESULT_OK) is \"%s\"\n",
            ok ? ok : "(null)");
    return 1;
  }
  printf("consumer_c: OK\n");
  return 0;
}
