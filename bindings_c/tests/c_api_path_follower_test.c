/* The C API suite (C99), the path follower: bad descs and paths refused
 * with the old path kept, update + tick_batch the same as step, and walks
 * to targets with every tick checked (finite, on the ground, planted feet
 * staying planted): the built-in walker, and real clips (../shared/data). */
#include "gait.h" /* first: the header compiles on its own */

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "c_test_support.h"

static void test_path_follower_errors(void) {
  gait_path_follower_desc d;
  gait_path_follower* f = (gait_path_follower*)kSentinel;
  gait_controller* c = make_controller(g_walker);
  gait_follow_command cmd, cmd2;
  gait_vec2 from = {0.0f, 0.0f}, pts[2];
  snapshot a, b;
  memset(&d, 0, sizeof d);
  d.speed = -1.0f;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_create(&d, &f, NULL));
  d.speed = (float)NAN;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_create(&d, &f, NULL));
  d.speed = 0.0f;
  d.corner_slowdown = 2.0f;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_create(&d, &f, NULL));
  d.corner_slowdown = 0.0f;
  d.fixed_facing = 1;
  d.facing = (float)INFINITY;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_create(&d, &f, NULL));
  d.fixed_facing = 0;
  d.struct_size = 2;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_create(&d, &f, NULL));
  d.struct_size = 0;
  d.allocator.free = counting_free;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_create(&d, &f, NULL));
  d.allocator.free = NULL;
  CHECK(f == (gait_path_follower*)kSentinel);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_create(&d, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_create(&d, &f, NULL));
  if (!f || !c) return;

  /* No path yet: arrived, standing still. */
  CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_update(f, c, &cmd, NULL));
  CHECK(cmd.arrived == 1 && cmd.velocity.x == 0.0f && cmd.velocity.z == 0.0f);

  pts[0].x = 0.0f;
  pts[0].z = 3.0f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_set_path(f, from, pts, 1, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_update(f, c, &cmd, NULL));
  CHECK(cmd.arrived == 0 && fabsf(cmd.remaining - 3.0f) < 1e-4f && cmd.velocity.z > 0.0f);
  /* Bad paths are refused and the old one stays. */
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_set_path(f, from, pts, 0, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_set_path(f, from, NULL, 1, NULL));
  pts[1].x = (float)NAN;
  pts[1].z = 1.0f;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_set_path(f, from, pts, 2, NULL));
  {
    gait_vec2 bad_from;
    bad_from.x = 0.0f;
    bad_from.z = (float)INFINITY;
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_set_target(f, bad_from, pts[0], NULL));
  }
  CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_update(f, c, &cmd2, NULL));
  CHECK(memcmp(&cmd, &cmd2, sizeof cmd) == 0);
  /* A bad dt: nothing ticks. */
  take_snapshot(c, &a);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_step(f, c, (float)NAN, &cmd, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_step(f, c, -1.0f, &cmd, NULL));
  take_snapshot(c, &b);
  CHECK(same_snapshot(&a, &b));
  CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_step(f, c, DT, NULL, NULL));
  gait_path_follower_destroy(f);
  gait_controller_destroy(c);
}

/* Whether the asset's envelope has walking straight ahead, facing forward
 * (what a path to a target straight ahead needs). */
static int can_walk_straight(const gait_asset* asset) {
  gait_range r;
  return gait_asset_speed_range(asset, 0.0f, &r, NULL) == GAIT_RESULT_OK && r.max > 0.1f;
}

/* gait_path_follower_update() + gait_controller_tick_batch() is
 * gait_path_follower_step(), bit for bit, all the way to the stop. */
static void test_update_then_batch_is_step(void) {
  gait_controller* a = make_controller(g_walker);
  gait_controller* b = make_controller(g_walker);
  gait_path_follower* fa = make_follower();
  gait_path_follower* fb = make_follower();
  gait_vec2 from = {0.0f, 0.0f}, to = {0.0f, 1.5f};
  snapshot sa, sb;
  int i, same = 1, stopped = 0;
  CHECK(a && b && fa && fb);
  if (!a || !b || !fa || !fb) return;
  CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_set_target(fa, from, to, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_set_target(fb, from, to, NULL));
  for (i = 0; i < (int)(20.0f / DT) && !stopped; ++i) {
    gait_follow_command ca, cb;
    gait_tick_input in;
    gait_result r;
    CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_step(fa, a, DT, &ca, NULL));
    CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_update(fb, b, &cb, NULL));
    in.dt = DT;
    in.velocity = cb.velocity;
    in.heading = cb.heading;
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick_batch(&b, &in, 1, &r, NULL));
    if (memcmp(&ca, &cb, sizeof ca) != 0) same = 0;
    take_snapshot(a, &sa);
    take_snapshot(b, &sb);
    if (!same_snapshot(&sa, &sb)) same = 0;
    stopped = ca.arrived && sa.state.locomotion == GAIT_LOCOMOTION_STANDING;
  }
  CHECK(same);
  if (can_walk_straight(g_walker)) CHECK(stopped);
  gait_controller_destroy(a);
  gait_controller_destroy(b);
  gait_path_follower_destroy(fa);
  gait_path_follower_destroy(fb);
}

/* Walk to a target and check every tick: finite, on the ground, planted
 * feet stay where they were planted. Returns the final distance (m). */
static float walk_to(const gait_asset* asset, gait_vec2 target, float max_seconds, int* arrived,
                     float* max_off_line) {
  gait_controller_desc cd;
  gait_controller* c = NULL;
  gait_path_follower* f = make_follower();
  gait_follow_command cmd;
  gait_controller_state s, prev;
  gait_transform root;
  gait_vec2 from = {0.0f, 0.0f};
  float dist = 1e9f;
  int i, ticks = (int)(max_seconds / DT), side, nan_seen = 0, on_ground = 1, lock_moved = 0;
  int supporting = 0;
  float slide = 0.0f;
  memset(&cd, 0, sizeof cd);
  cd.asset = asset;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&cd, &c, NULL));
  *arrived = 0;
  *max_off_line = 0.0f;
  if (!c || !f) return dist;
  CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_set_target(f, from, target, NULL));
  prev = get_state(c);
  for (i = 0; i < ticks; ++i) {
    CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_step(f, c, DT, &cmd, NULL));
    if (!controller_outputs_finite(c)) nan_seen = 1;
    s = get_state(c);
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root(c, &root, NULL));
    if (fabsf(root.translation[1]) > 1e-5f) on_ground = 0;
    for (side = 0; side < 2; ++side) {
      const gait_foot_state* ft = &s.feet[side];
      CHECK(ft->phase >= GAIT_FOOT_PHASE_FLYING && ft->phase <= GAIT_FOOT_PHASE_DEPARTING);
      /* What touches and how much, by phase. */
      CHECK(ft->contact >= 0.0f && ft->contact <= 1.0f);
      CHECK(ft->contact_part == (ft->phase == GAIT_FOOT_PHASE_FLYING    ? GAIT_FOOT_CONTACT_NONE
                                 : ft->phase == GAIT_FOOT_PHASE_LANDING ? GAIT_FOOT_CONTACT_HEEL
                                 : ft->phase == GAIT_FOOT_PHASE_SUPPORTING
                                     ? GAIT_FOOT_CONTACT_FOOT
                                     : GAIT_FOOT_CONTACT_TOE));
      if (ft->phase == GAIT_FOOT_PHASE_FLYING) CHECK(ft->contact == 0.0f);
      if (ft->phase == GAIT_FOOT_PHASE_SUPPORTING) CHECK(ft->contact == 1.0f);
      /* Only the whole foot (Supporting) or the toe (Departing) is pinned,
       * at a point on the ground, which stays put while the same part
       * holds it. */
      if (ft->locked) {
        CHECK((ft->phase == GAIT_FOOT_PHASE_SUPPORTING &&
               ft->contact_part == GAIT_FOOT_CONTACT_FOOT) ||
              (ft->phase == GAIT_FOOT_PHASE_DEPARTING &&
               ft->contact_part == GAIT_FOOT_CONTACT_TOE));
        CHECK(ft->lock_position[1] == 0.0f);
      }
      if (ft->locked && prev.feet[side].locked &&
          ft->contact_part == prev.feet[side].contact_part &&
          memcmp(ft->lock_position, prev.feet[side].lock_position, sizeof ft->lock_position) != 0)
        lock_moved = 1;
      /* A pinned Supporting ankle is right above its lock. */
      if (ft->locked && ft->phase == GAIT_FOOT_PHASE_SUPPORTING) {
        const float miss = hypotf(ft->ankle_position[0] - ft->lock_position[0],
                                  ft->ankle_position[2] - ft->lock_position[2]);
        if (miss > slide) slide = miss;
        ++supporting;
      }
    }
    CHECK(s.quality >= 0.0f && s.quality <= 1.0f);
    {
      /* Distance from the straight line start -> target. */
      const float lx = target.x, lz = target.z, len = sqrtf(lx * lx + lz * lz);
      const float off = fabsf(s.position.x * lz - s.position.z * lx) / len;
      if (off > *max_off_line) *max_off_line = off;
    }
    prev = s;
    if (cmd.arrived && s.locomotion == GAIT_LOCOMOTION_STANDING) {
      *arrived = 1;
      break;
    }
  }
  CHECK(!nan_seen);
  CHECK(on_ground);
  CHECK(!lock_moved);
  CHECK(supporting > 0); /* the foot checks above did run */
  CHECK(slide < 1e-3f);   /* 1 mm */
  check_pose_consistent(c);
  s = get_state(c);
  dist = hypotf(s.position.x - target.x, s.position.z - target.z);
  gait_controller_destroy(c);
  gait_path_follower_destroy(f);
  return dist;
}

/* The flow with the built-in walker: walk to a target straight ahead (the
 * cycle walks along +Z, where a new controller faces). Every tick is checked
 * (walk_to); arriving is asserted when the envelope says the asset can walk
 * straight ahead facing forward — the walker is not assumed to. */
static void test_walk_walker(void) {
  gait_vec2 target = {0.0f, 2.5f};
  int arrived = 0;
  float off = 0.0f;
  const float dist = walk_to(g_walker, target, 40.0f, &arrived, &off);
  printf("  walker: arrived %d, final distance %.3f m, largest distance off the line %.3f m\n",
         arrived, (double)dist, (double)off);
  if (can_walk_straight(g_walker)) {
    CHECK(arrived);
    CHECK(dist < 0.2f);
  } else {
    printf("  NOTE: the walker's envelope has no forward walk at 0 rad/s; arrival not asserted\n");
  }
}

/* ---- real clips (../shared/data) ------------------------------------------------- */

static void test_real_clips(void) {
  char path[1024];
  gait_asset_bake_desc d;
  gait_asset* a = NULL;
  gait_asset_info info;
  test_error e;
  test_error_init(&e);
  if (have_data("gltf/CesiumMan.glb", path, sizeof path)) {
    small_walker_bake_desc(&d);
    d.source_path = path;
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_bake(&d, &a, &e.err));
    if (a) {
      memset(&info, 0, sizeof info);
      CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(a, &info, NULL));
      CHECK(info.joint_count == 19); /* data/README.md: the skin has 19 joints */
      gait_asset_destroy(a);
      a = NULL;
    }
    d.clip_name = "NoSuchClip";
    EXPECT_BAKE_FAILURE(GAIT_RESULT_NOT_FOUND, &d, "missing glTF clip");
  }
  if (have_data("bvh/cmu_02_01_walk.bvh", path, sizeof path)) {
    /* A real walk steers: walk a square and come back. */
    gait_controller* c = NULL;
    gait_path_follower* f = make_follower();
    gait_controller_desc cd;
    gait_controller_state s;
    gait_follow_command cmd;
    gait_range turns;
    gait_vec2 from = {0.0f, 0.0f};
    gait_vec2 square[4];
    float worst = 0.0f;
    int i, arrived = 0;
    square[0].x = 0.0f; square[0].z = 2.0f;
    square[1].x = 2.0f; square[1].z = 2.0f;
    square[2].x = 2.0f; square[2].z = 0.0f;
    square[3].x = 0.0f; square[3].z = 0.0f;
    small_walker_bake_desc(&d);
    d.source_path = path;
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_bake(&d, &a, &e.err));
    if (!a || !f) return;
    /* The envelope says it can turn at a walking pace. */
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_turn_rate_range(a, 1.0f, &turns, NULL));
    CHECK(turns.max > 0.0f && turns.min < 0.0f);
    /* To a target off to the side, every tick checked (feet, NaN, ground). */
    {
      gait_vec2 target = {2.0f, 3.0f};
      float off = 0.0f, dist;
      dist = walk_to(a, target, 30.0f, &arrived, &off);
      printf("  cmu_02_01 to (2, 3): arrived %d, final distance %.3f m\n", arrived, (double)dist);
      CHECK(arrived);
      CHECK(dist < 0.2f);
      arrived = 0;
    }
    memset(&cd, 0, sizeof cd);
    cd.asset = a;
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&cd, &c, NULL));
    if (c) {
      CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_set_path(f, from, square, 4, NULL));
      for (i = 0; i < (int)(40.0f / DT); ++i) {
        float dmin = 1e9f;
        int k;
        CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_step(f, c, DT, &cmd, NULL));
        s = get_state(c);
        /* Distance to the square's edges. */
        for (k = 0; k < 4; ++k) {
          const gait_vec2 p0 = k == 0 ? from : square[k - 1], p1 = square[k];
          const float ex = p1.x - p0.x, ez = p1.z - p0.z;
          float t = ((s.position.x - p0.x) * ex + (s.position.z - p0.z) * ez) / (ex * ex + ez * ez);
          float dx, dz, dd;
          t = t < 0.0f ? 0.0f : t > 1.0f ? 1.0f : t;
          dx = s.position.x - (p0.x + t * ex);
          dz = s.position.z - (p0.z + t * ez);
          dd = sqrtf(dx * dx + dz * dz);
          if (dd < dmin) dmin = dd;
        }
        if (dmin > worst) worst = dmin;
        if (cmd.arrived && s.locomotion == GAIT_LOCOMOTION_STANDING) {
          arrived = 1;
          break;
        }
      }
      CHECK(controller_outputs_finite(c));
      s = get_state(c);
      printf("  cmu_02_01 square: arrived %d after %.1f s, final error %.3f m, largest path error %.3f m\n",
             arrived, (double)((float)i * DT), (double)hypotf(s.position.x, s.position.z), (double)worst);
      CHECK(arrived);
      CHECK(hypotf(s.position.x, s.position.z) < 0.2f);
      CHECK(worst < 0.5f); /* corners are cut by the 0.7 m lookahead */
      gait_controller_destroy(c);
    }
    gait_path_follower_destroy(f);
    gait_asset_destroy(a);
  }
}

int main(void) {
  static const named_test tests[] = {
      {"path_follower_errors", test_path_follower_errors},
      {"update_then_batch_is_step", test_update_then_batch_is_step},
      {"walk_walker", test_walk_walker},
      {"real_clips", test_real_clips},
  };
  return run_walker_suite("gait_c_api_path_follower_tests", tests, sizeof tests / sizeof tests[0]);
}
