/* The C API suite (C99), the controller: bad descs, pose buffers, bad
 * ticks refused with nothing changed, clamped ticks logged, batches the
 * same as single ticks, reset and teleport, and the allocation hooks and
 * lifetimes of asset, controller and path follower. */
#include "gait.h" /* first: the header compiles on its own */

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "c_test_support.h"

/* A controller that must fail to be made with `expected`, leaving its
 * output alone. */
static void expect_create_failure(gait_result expected, const gait_controller_desc* d,
                                  const char* what, const char* file, int line) {
  gait_controller* c = (gait_controller*)kSentinel;
  test_error e;
  gait_result r;
  test_error_init(&e);
  r = gait_controller_create(d, &c, &e.err);
  check_failure(expected, r, c == (gait_controller*)kSentinel, e.text, "controller", what, file,
                line);
}
#define EXPECT_CREATE_FAILURE(expected, desc, what) \
  expect_create_failure(expected, desc, what, __FILE__, __LINE__)

static void test_controller_create_errors(void) {
  gait_controller_desc d;
  gait_controller* c = NULL;
  memset(&d, 0, sizeof d);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_create(NULL, &c, NULL));
  d.asset = g_walker;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_create(&d, NULL, NULL));
  d.asset = NULL;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "no asset");
  d.asset = g_walker;
  d.struct_size = sizeof d - 4;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "struct_size");
  d.struct_size = sizeof d;
  d.turn_gain = -1.0f;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "negative turn_gain");
  d.turn_gain = 0.0f;
  d.max_speed = (float)NAN;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "NaN max_speed");
  d.max_speed = -0.5f;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "negative max_speed");
  d.max_speed = 0.0f;
  d.max_substep = (float)INFINITY;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "infinite max_substep");
  d.max_substep = 0.0f;
  d.mode = (gait_controller_mode)7;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "mode 7");
  d.mode = GAIT_CONTROLLER_MODE_GAIT;
  d.start_position.x = (float)NAN;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "NaN start");
  d.start_position.x = 0.0f;
  d.allocator.alloc = counting_alloc;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "alloc without free");
  d.allocator.alloc = NULL;
  /* And with everything fixed it works. */
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&d, &c, NULL));
  CHECK(gait_controller_destroy(c) == GAIT_RESULT_OK);
  c = NULL;
  /* A start position and heading may be negative; max_substep is 0.001..1 s
   * and max_tick at most 10 s. */
  memset(&d, 0, sizeof d);
  d.asset = g_walker;
  d.start_position.x = -3.0f;
  d.start_position.z = -2.0f;
  d.start_heading = -2.5f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&d, &c, NULL));
  if (c) {
    gait_controller_state s = get_state(c);
    CHECK(s.position.x == -3.0f && s.position.z == -2.0f);
    CHECK(fabsf(wrap_angle(s.facing + 2.5f)) < 1e-4f);
    gait_controller_destroy(c);
    c = NULL;
  }
  memset(&d, 0, sizeof d);
  d.asset = g_walker;
  d.max_substep = 0.0005f;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "max_substep 0.0005");
  d.max_substep = 1.5f;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "max_substep 1.5");
  d.max_substep = 1.0f;
  d.max_tick = 10.5f;
  EXPECT_CREATE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "max_tick 10.5");
  d.max_tick = 10.0f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&d, &c, NULL));
  CHECK(gait_controller_destroy(c) == GAIT_RESULT_OK);
  CHECK(gait_controller_destroy(NULL) == GAIT_RESULT_OK);
  CHECK(gait_asset_destroy(NULL) == GAIT_RESULT_OK);
  CHECK(gait_path_follower_destroy(NULL) == GAIT_RESULT_OK);
}

static void test_pose_buffers(void) {
  gait_controller* c = make_controller(g_walker);
  gait_transform local[MAX_JOINTS];
  gait_mat4 model[MAX_JOINTS];
  int32_t n = -1;
  const int32_t joints = g_info.joint_count;
  CHECK(c != NULL);
  if (!c) return;
  memset(local, 0xAB, sizeof local);
  CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL, gait_controller_get_local_pose(c, local, joints - 1, &n, NULL));
  CHECK(n == joints);
  {
    unsigned char pattern[sizeof(gait_transform)];
    memset(pattern, 0xAB, sizeof pattern);
    CHECK(memcmp(&local[0], pattern, sizeof pattern) == 0); /* untouched */
  }
  n = -1;
  CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL, gait_controller_get_local_pose(c, NULL, 0, &n, NULL));
  CHECK(n == joints);
  n = -1;
  CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL, gait_controller_get_model_pose(c, model, 0, &n, NULL));
  CHECK(n == joints);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_model_pose(c, NULL, 3, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_model_pose(c, model, -3, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_local_pose(c, local, joints, NULL, NULL));
  /* Exactly joint_count fits. */
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_local_pose(c, local, joints, &n, NULL));
  CHECK(n == joints);
  check_pose_consistent(c);
  gait_controller_destroy(c);
}

/* NaN, negative and infinite input: refused, nothing changes, the next
 * valid tick works and nothing NaN comes out. */
static void test_bad_ticks(void) {
  gait_controller* c = make_controller(g_walker);
  snapshot before, after;
  gait_tick_input in;
  test_error e;
  int i;
  CHECK(c != NULL);
  if (!c) return;
  test_error_init(&e);
  for (i = 0; i < 30; ++i) CHECK(tick(c, DT, 0.0f, 1.0f, 0.0f));
  take_snapshot(c, &before);
  for (i = 0; i < 8; ++i) {
    in.dt = DT;
    in.velocity.x = 0.0f;
    in.velocity.z = 1.0f;
    in.heading = 0.0f;
    switch (i) {
      case 0: in.dt = (float)NAN; break;
      case 1: in.dt = -0.01f; break;
      case 2: in.dt = (float)INFINITY; break;
      case 3: in.velocity.x = (float)NAN; break;
      case 4: in.velocity.z = (float)-INFINITY; break;
      case 5: in.heading = (float)NAN; break;
      case 6: in.heading = (float)INFINITY; break;
      default: in.velocity.x = in.velocity.z = (float)NAN; break;
    }
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick(c, &in, &e.err));
    CHECK(e.text[0] != '\0');
    take_snapshot(c, &after);
    CHECK(same_snapshot(&before, &after));
  }
  /* Teleport with NaN: refused, unchanged. */
  {
    gait_vec2 p;
    p.x = (float)NAN;
    p.z = 0.0f;
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_teleport(c, p, 0.0f, NULL));
    p.x = 0.0f;
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_teleport(c, p, (float)NAN, NULL));
    take_snapshot(c, &after);
    CHECK(same_snapshot(&before, &after));
  }
  /* dt = 0 refreshes the pose only. */
  CHECK(tick(c, 0.0f, 0.0f, 1.0f, 0.0f));
  take_snapshot(c, &after);
  CHECK(memcmp(after.local, before.local, sizeof after.local) == 0);
  CHECK(after.state.position.x == before.state.position.x && after.state.position.z == before.state.position.z);
  /* And it goes on walking, finite. */
  for (i = 0; i < 60; ++i) {
    CHECK(tick(c, DT, 0.0f, 1.0f, 0.0f));
    CHECK(controller_outputs_finite(c));
  }
  take_snapshot(c, &after);
  CHECK(!same_snapshot(&before, &after));
  gait_controller_destroy(c);
}

static void test_clamped_tick_is_logged(void) {
  gait_controller_desc d;
  gait_controller* c = NULL;
  log_capture log;
  gait_controller_state s;
  memset(&d, 0, sizeof d);
  memset(&log, 0, sizeof log);
  d.asset = g_walker;
  d.logger = logger_of(&log);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&d, &c, NULL));
  if (!c) return;
  CHECK(tick(c, 2.0f, 0.0f, 1.0f, 0.0f)); /* > max_tick 0.5 */
  s = get_state(c);
  CHECK(s.last_tick_clamped == 1);
  CHECK(s.last_tick_substeps >= 30); /* 0.5 s in steps of at most 1/60 s */
  CHECK(log.count[GAIT_LOG_LEVEL_WARNING] == 1);
  CHECK(tick(c, DT, 0.0f, 1.0f, 0.0f));
  s = get_state(c);
  CHECK(s.last_tick_clamped == 0 && s.last_tick_substeps == 1);
  /* A failing call is logged at ERROR with the err text; an undersized
   * buffer is an answer, not logged. */
  {
    test_error e;
    gait_tick_input in;
    gait_transform one;
    int32_t n;
    test_error_init(&e);
    in.dt = (float)NAN;
    in.velocity.x = in.velocity.z = in.heading = 0.0f;
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick(c, &in, &e.err));
    CHECK(log.count[GAIT_LOG_LEVEL_ERROR] == 1);
    CHECK(strcmp(log.last, e.text) == 0);
    CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL, gait_controller_get_local_pose(c, &one, 1, &n, NULL));
    CHECK(log.count[GAIT_LOG_LEVEL_ERROR] == 1);
  }
  gait_controller_destroy(c);
}

static void test_tick_batch(void) {
  gait_controller* batch[3];
  gait_controller* ref[3];
  gait_tick_input in[3];
  gait_result results[3];
  snapshot a, b;
  test_error e;
  int i, k;
  test_error_init(&e);
  for (i = 0; i < 3; ++i) {
    batch[i] = make_controller(g_walker);
    ref[i] = make_controller(g_walker);
    CHECK(batch[i] && ref[i]);
    if (!batch[i] || !ref[i]) return;
    in[i].dt = DT;
    in[i].velocity.x = 0.3f * (float)i;
    in[i].velocity.z = 1.0f;
    in[i].heading = 0.2f * (float)i;
  }
  /* A batch is the same as ticking one by one. */
  for (k = 0; k < 90; ++k) {
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick_batch(batch, in, 3, results, NULL));
    for (i = 0; i < 3; ++i) CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick(ref[i], &in[i], NULL));
  }
  for (i = 0; i < 3; ++i) {
    take_snapshot(batch[i], &a);
    take_snapshot(ref[i], &b);
    CHECK(same_snapshot(&a, &b));
  }
  /* A bad entry fails alone; the others still tick. */
  in[1].heading = (float)NAN;
  take_snapshot(batch[1], &a);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick_batch(batch, in, 3, results, &e.err));
  CHECK(results[0] == GAIT_RESULT_OK && results[1] == GAIT_RESULT_INVALID_ARGUMENT &&
        results[2] == GAIT_RESULT_OK);
  CHECK(strstr(e.text, "[1]") != NULL);
  take_snapshot(batch[1], &b);
  CHECK(same_snapshot(&a, &b));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick(ref[0], &in[0], NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick(ref[2], &in[2], NULL));
  take_snapshot(batch[2], &a);
  take_snapshot(ref[2], &b);
  CHECK(same_snapshot(&a, &b));
  in[1].heading = 0.2f;
  /* A NULL entry likewise. */
  {
    gait_controller* with_null[3];
    with_null[0] = batch[0];
    with_null[1] = NULL;
    with_null[2] = batch[2];
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick_batch(with_null, in, 3, results, NULL));
    CHECK(results[0] == GAIT_RESULT_OK && results[1] == GAIT_RESULT_INVALID_ARGUMENT &&
          results[2] == GAIT_RESULT_OK);
  }
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick_batch(NULL, NULL, 0, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick_batch(NULL, in, 3, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick_batch(batch, NULL, 3, NULL, NULL));
  for (i = 0; i < 3; ++i) {
    CHECK(controller_outputs_finite(batch[i]));
    gait_controller_destroy(batch[i]);
    gait_controller_destroy(ref[i]);
  }
}

static float yaw_of_rotation(const float q[4]) {
  /* The yaw of the rotated +Z axis. */
  const float x = q[0], y = q[1], z = q[2], w = q[3];
  const float fx = 2 * (x * z + w * y);
  const float fz = 1 - 2 * (x * x + y * y);
  return atan2f(fx, fz);
}

static void test_reset_and_teleport(void) {
  gait_controller_desc d;
  gait_controller* c = NULL;
  gait_controller_state s;
  gait_transform root;
  gait_vec2 p;
  int i;
  memset(&d, 0, sizeof d);
  d.asset = g_walker;
  d.start_position.x = 1.0f;
  d.start_position.z = 2.0f;
  d.start_heading = 0.5f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&d, &c, NULL));
  if (!c) return;
  s = get_state(c);
  CHECK(s.position.x == 1.0f && s.position.z == 2.0f);
  CHECK(fabsf(wrap_angle(s.facing - 0.5f)) < 1e-4f);
  CHECK(s.locomotion == GAIT_LOCOMOTION_STANDING);
  CHECK(s.speed == 0.0f);
  for (i = 0; i < 60; ++i) CHECK(tick(c, DT, 0.0f, 1.0f, 0.0f));
  p.x = 5.0f;
  p.z = -3.0f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_teleport(c, p, 1.0f, NULL));
  s = get_state(c);
  CHECK(s.position.x == 5.0f && s.position.z == -3.0f);
  CHECK(fabsf(wrap_angle(s.facing - 1.0f)) < 1e-4f);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root(c, &root, NULL));
  CHECK(fabsf(root.translation[0] - 5.0f) < 1e-5f && fabsf(root.translation[2] + 3.0f) < 1e-5f);
  CHECK(fabsf(wrap_angle(yaw_of_rotation(root.rotation) - 1.0f)) < 1e-4f);
  CHECK(controller_outputs_finite(c));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_reset(c, NULL));
  s = get_state(c);
  CHECK(s.position.x == 1.0f && s.position.z == 2.0f);
  CHECK(fabsf(wrap_angle(s.facing - 0.5f)) < 1e-4f);
  CHECK(s.locomotion == GAIT_LOCOMOTION_STANDING);
  CHECK(s.last_tick_substeps == 0);
  gait_controller_destroy(c);
}

/* ---- allocation, logging, lifetime ----------------------------------------- */

static void test_allocator_and_lifetime(void) {
  counting_allocator asset_hooks, ctl_hooks, follower_hooks;
  gait_asset_load_desc ld;
  gait_controller_desc cd;
  gait_path_follower_desc fd;
  gait_asset* a = NULL;
  gait_controller *inherits = NULL, *own = NULL;
  gait_path_follower* f = NULL;
  char path[512];
  long after_asset;
  int i;
  memset(&asset_hooks, 0, sizeof asset_hooks);
  memset(&ctl_hooks, 0, sizeof ctl_hooks);
  memset(&follower_hooks, 0, sizeof follower_hooks);
  /* The walker from a file, loaded with counting hooks. */
  tmp_path(path, sizeof path, "walker.gait");
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_save(g_walker, path, NULL));
  memset(&ld, 0, sizeof ld);
  ld.path = path;
  ld.allocator = hooks_of(&asset_hooks);
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_load(&ld, &a, NULL));
  if (!a) return;
  CHECK(asset_hooks.allocs >= 1);
  after_asset = asset_hooks.allocs;
  /* Zero hooks in the desc: the asset's are used. */
  memset(&cd, 0, sizeof cd);
  cd.asset = a;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&cd, &inherits, NULL));
  CHECK(asset_hooks.allocs > after_asset);
  /* Its own hooks. */
  cd.allocator = hooks_of(&ctl_hooks);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&cd, &own, NULL));
  CHECK(ctl_hooks.allocs >= 1);
  memset(&fd, 0, sizeof fd);
  fd.allocator = hooks_of(&follower_hooks);
  CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_create(&fd, &f, NULL));
  CHECK(follower_hooks.allocs >= 1);
  /* The path is the follower's: set_target allocates it through the
   * follower's hooks. Ticks and queries then allocate nothing through any. */
  {
    const long follower_before = follower_hooks.allocs;
    long before;
    gait_range r;
    gait_vec2 from = {0.0f, 0.0f}, to = {0.0f, 2.0f};
    CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_set_target(f, from, to, NULL));
    CHECK(follower_hooks.allocs > follower_before);
    before = asset_hooks.allocs + ctl_hooks.allocs + follower_hooks.allocs;
    for (i = 0; i < 30; ++i) {
      CHECK(tick(inherits, DT, 0.0f, 1.0f, 0.0f));
      CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_step(f, own, DT, NULL, NULL));
      (void)gait_asset_speed_range(a, 0.0f, &r, NULL);
    }
    CHECK(asset_hooks.allocs + ctl_hooks.allocs + follower_hooks.allocs == before);
  }
  /* The asset may go first: the controllers keep it alive. */
  CHECK(gait_asset_destroy(a) == GAIT_RESULT_OK);
  CHECK(asset_hooks.frees < asset_hooks.allocs);
  for (i = 0; i < 30; ++i) CHECK(tick(inherits, DT, 0.0f, 1.0f, 0.0f));
  CHECK(controller_outputs_finite(inherits));
  {
    const gait_asset* back = NULL;
    gait_asset_info info;
    memset(&info, 0, sizeof info);
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_asset(own, &back, NULL));
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(back, &info, NULL));
    CHECK(info.sample_count == g_info.sample_count);
  }
  gait_controller_destroy(inherits);
  CHECK(asset_hooks.frees < asset_hooks.allocs); /* `own` still holds it */
  gait_controller_destroy(own);
  gait_path_follower_destroy(f);
  CHECK(asset_hooks.allocs == asset_hooks.frees);
  CHECK(ctl_hooks.allocs == ctl_hooks.frees);
  CHECK(follower_hooks.allocs == follower_hooks.frees);

  /* An allocator that fails: OUT_OF_MEMORY, nothing leaked, no handle. */
  {
    counting_allocator failing;
    long n;
    memset(&failing, 0, sizeof failing);
    /* Fail the first, then the second, ... allocation until one succeeds. */
    for (n = 1; n <= 4; ++n) {
      gait_asset* none = (gait_asset*)kSentinel;
      gait_result r;
      failing.allocs = failing.frees = 0;
      failing.fail_from = n;
      ld.allocator = hooks_of(&failing);
      r = gait_asset_load(&ld, &none, NULL);
      if (r == GAIT_RESULT_OK) {
        gait_asset_destroy(none);
        break;
      }
      CHECK(r == GAIT_RESULT_OUT_OF_MEMORY);
      CHECK(none == (gait_asset*)kSentinel);
      CHECK(failing.allocs == failing.frees);
    }
    CHECK(n >= 2); /* at least the first allocation was refused */
    memset(&failing, 0, sizeof failing);
    failing.fail_from = 1;
    cd.allocator = hooks_of(&failing);
    cd.asset = g_walker;
    own = (gait_controller*)kSentinel;
    CHECK_RESULT(GAIT_RESULT_OUT_OF_MEMORY, gait_controller_create(&cd, &own, NULL));
    CHECK(own == (gait_controller*)kSentinel);
    fd.allocator = hooks_of(&failing);
    f = (gait_path_follower*)kSentinel;
    CHECK_RESULT(GAIT_RESULT_OUT_OF_MEMORY, gait_path_follower_create(&fd, &f, NULL));
    CHECK(f == (gait_path_follower*)kSentinel);
  }
}

int main(void) {
  static const named_test tests[] = {
      {"controller_create_errors", test_controller_create_errors},
      {"pose_buffers", test_pose_buffers},
      {"bad_ticks", test_bad_ticks},
      {"clamped_tick_is_logged", test_clamped_tick_is_logged},
      {"tick_batch", test_tick_batch},
      {"reset_and_teleport", test_reset_and_teleport},
      {"allocator_and_lifetime", test_allocator_and_lifetime},
  };
  return run_walker_suite("gait_c_api_controller_tests", tests, sizeof tests / sizeof tests[0]);
}
