/* Gait from C: get an asset, walk a character to a target, read its pose.
 *
 *   doc_example              bakes the built-in walker on a small grid
 *   doc_example walk.gait    loads a baked asset (e.g. from `gait bake`)
 *
 * Returns 0 unless a call failed. */
#include <stdio.h>
#include <stdlib.h>

#include "gait.h"

/* Reports a failed call with its detail; returns 1 if it failed. */
static int failed(gait_result r, const gait_error* err, const char* what) {
  if (r == GAIT_RESULT_OK) return 0;
  fprintf(stderr, "%s failed: %s\n  %s\n", what, gait_result_string(r), err->message);
  return 1;
}

static void print_log(gait_log_level level, const char* message, void* user_data) {
  (void)user_data;
  fprintf(stderr, "[gait %s] %s\n", level == GAIT_LOG_LEVEL_ERROR ? "error" : "info", message);
}

int main(int argc, char** argv) {
  char text[512] = "";
  gait_error err = {NULL, 0, 0, GAIT_RESULT_OK};
  gait_asset* asset = NULL;
  gait_controller* character = NULL;
  gait_path_follower* follower = NULL;
  gait_transform* pose = NULL;
  gait_asset_info info = {0};
  gait_controller_desc cdesc = {0};
  gait_path_follower_desc fdesc = {0};
  gait_controller_state state = {0};
  gait_vec2 start = {0.0f, 0.0f};
  gait_vec2 target = {0.0f, 3.0f}; /* 3 m ahead: a new character faces +Z */
  gait_range speeds;
  int32_t joints = 0;
  int tick, arrived = 0, status = EXIT_FAILURE;
  const float dt = 1.0f / 60.0f;

  err.message = text;
  err.message_capacity = sizeof text;

  /* 1. The asset: immutable, shared by every character that uses it. */
  if (argc > 1) {
    gait_asset_load_desc load = {0}; /* zero = defaults */
    load.path = argv[1];
    load.logger.func = print_log;
    if (failed(gait_asset_load(&load, &asset, &err), &err, "gait_asset_load")) goto done;
  } else {
    gait_asset_bake_desc bake = {0}; /* zero = the built-in walker, default box */
    gait_param_axis turn = {-3.14159f, 3.14159f, 9}, stride = {0.0f, 2.5f, 9};
    gait_param_axis facing = {-3.14159f, 3.14159f, 5}, cadence = {0.6f, 1.6f, 3};
    bake.box.turn = turn; /* a small grid: well under a second */
    bake.box.stride = stride;
    bake.box.facing = facing;
    bake.box.cadence = cadence;
    bake.logger.func = print_log;
    if (failed(gait_asset_bake(&bake, &asset, &err), &err, "gait_asset_bake")) goto done;
  }
  if (failed(gait_asset_get_info(asset, &info, &err), &err, "gait_asset_get_info")) goto done;
  printf("asset: %d joints, %d of %d samples usable\n", info.joint_count,
         info.indexed_sample_count, info.sample_count);

  /* 2. The envelope: what an AI planner may ask of this character. */
  if (gait_asset_speed_range(asset, 0.0f, &speeds, NULL) == GAIT_RESULT_OK)
    printf("walking straight: %.2f to %.2f m/s\n", speeds.min, speeds.max);
  else
    printf("walking straight facing forward: no valid sample\n");

  /* 3. A character and a path follower. The pose buffer is the caller's. */
  cdesc.asset = asset;
  if (failed(gait_controller_create(&cdesc, &character, &err), &err, "gait_controller_create"))
    goto done;
  if (failed(gait_path_follower_create(&fdesc, &follower, &err), &err, "gait_path_follower_create"))
    goto done;
  if (failed(gait_path_follower_set_target(follower, start, target, &err), &err, "set_target"))
    goto done;
  pose = (gait_transform*)malloc(sizeof(gait_transform) * (size_t)info.joint_count);
  if (!pose) goto done;

  /* 4. The game loop: step, then read what the renderer needs. */
  for (tick = 0; tick < 30 * 60 && !arrived; ++tick) {
    gait_follow_command cmd;
    if (failed(gait_path_follower_step(follower, character, dt, &cmd, &err), &err, "step")) goto done;
    if (failed(gait_controller_get_local_pose(character, pose, info.joint_count, &joints, &err),
               &err, "get_local_pose"))
      goto done;
    if (failed(gait_controller_get_state(character, &state, &err), &err, "get_state")) goto done;
    arrived = cmd.arrived && state.locomotion == GAIT_LOCOMOTION_STANDING;
    if (tick % 60 == 0 || arrived)
      printf("t=%5.2f s  position (%5.2f, %5.2f)  speed %.2f m/s  left foot %s\n", tick * dt,
             state.position.x, state.position.z, state.speed,
             state.feet[GAIT_SIDE_LEFT].locked ? "planted" : "moving");
  }
  printf(arrived ? "arrived\n" : "did not arrive in 30 s\n");
  status = EXIT_SUCCESS;

done:
  /* Destroy in any order; NULL is fine. */
  gait_path_follower_destroy(follower);
  gait_controller_destroy(character);
  gait_asset_destroy(asset);
  free(pose);
  return status;
}
