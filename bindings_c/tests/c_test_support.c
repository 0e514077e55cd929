#include "c_test_support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int g_checks = 0;
int g_failures = 0;

#define TEST_PI 3.14159265358979f
#define MAX_JOINTS 256

void test_error_init(test_error* e) {
  memset(e, 0, sizeof *e);
  e->err.message = e->text;
  e->err.message_capacity = sizeof e->text;
}

void small_walker_bake_desc(gait_asset_bake_desc* d) {
  memset(d, 0, sizeof *d);
  d->struct_size = sizeof *d;
  d->box.turn.min = -TEST_PI;
  d->box.turn.max = TEST_PI;
  d->box.turn.count = 9;
  d->box.stride.min = 0.0f;
  d->box.stride.max = 2.5f;
  d->box.stride.count = 9;
  d->box.facing.min = -TEST_PI;
  d->box.facing.max = TEST_PI;
  d->box.facing.count = 5;
  d->box.cadence.min = 0.6f;
  d->box.cadence.max = 1.6f;
  d->box.cadence.count = 3;
  d->box.refine_levels = -1; /* none */
  d->threads = 2;
}

static int all_finite(const float* v, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (!isfinite(v[i])) return 0;
  return 1;
}

static int transform_finite(const gait_transform* t) {
  return all_finite(t->translation, 3) && all_finite(t->rotation, 4) && all_finite(t->scale, 3);
}

int controller_outputs_finite(const gait_controller* c) {
  gait_transform local[MAX_JOINTS]; /* on the stack: callers run on several threads */
  gait_mat4 model[MAX_JOINTS];
  gait_transform root;
  gait_controller_state s;
  int32_t n = 0, m = 0, i;
  if (gait_controller_get_local_pose(c, local, MAX_JOINTS, &n, NULL) != GAIT_RESULT_OK) return 0;
  if (gait_controller_get_model_pose(c, model, MAX_JOINTS, &m, NULL) != GAIT_RESULT_OK) return 0;
  if (gait_controller_get_root(c, &root, NULL) != GAIT_RESULT_OK) return 0;
  memset(&s, 0, sizeof s);
  if (gait_controller_get_state(c, &s, NULL) != GAIT_RESULT_OK) return 0;
  for (i = 0; i < n; ++i)
    if (!transform_finite(&local[i])) return 0;
  for (i = 0; i < m; ++i)
    if (!all_finite(model[i].m, 16)) return 0;
  if (!transform_finite(&root)) return 0;
  if (!isfinite(s.position.x) || !isfinite(s.position.z) || !isfinite(s.path_heading) ||
      !isfinite(s.facing) || !isfinite(s.speed) || !isfinite(s.stopping_distance) ||
      !isfinite(s.cycle_phase) || !isfinite(s.quality) || !isfinite(s.params.turn) || !isfinite(s.params.stride) ||
      !isfinite(s.params.facing) || !isfinite(s.params.cadence))
    return 0;
  for (i = 0; i < 2; ++i)
    if (!all_finite(s.feet[i].lock_position, 3) || !all_finite(s.feet[i].ankle_position, 3) ||
        !isfinite(s.feet[i].ik_residual))
      return 0;
  return 1;
}

int test_summary(const char* name) {
  if (g_failures) {
    fprintf(stderr, "%s: %d of %d checks FAILED\n", name, g_failures, g_checks);
    return EXIT_FAILURE;
  }
  printf("%s: all %d checks passed\n", name, g_checks);
  return EXIT_SUCCESS;
}
