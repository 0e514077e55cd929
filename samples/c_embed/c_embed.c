/* c_embed: Gait embedded in a minimal engine-like C program.
 *
 * An "engine" with a fixed 60 Hz update, a few entities that each own a
 * Gait controller and path follower, and a "render" step that reads the
 * pose and root transform into the engine's own buffers. Every entity walks
 * laps around its square; positions are printed twice a second.
 *
 *   c_embed [--asset FILE.gait | --source CLIP.bvh|.glb] [--side M] [--seconds S]
 *
 * Without --asset or --source the built-in walker is baked on a small grid.
 * The update computes all commands first, then ticks every controller with
 * one gait_controller_tick_batch() call, as an engine's job system would.
 * Each entity has a capsule that the engine moves by the controller's root
 * delta (the smooth path root) and hands back with
 * gait_controller_set_position(), as a physics step would; footsteps come
 * from the events; halfway through, the engine quicksaves every controller
 * (gait_controller_save_state) and at the end it restores them and checks
 * that the capsules are back where they were.
 * Exit status: 0 when no Gait call failed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait.h"

#define ENTITIES 2
#define CORNERS 4

typedef struct entity {
  const char* name;
  gait_controller* controller;
  gait_path_follower* follower;
  gait_vec2 corners[CORNERS]; /* the square, visited in order */
  int laps;                   /* completed */
  /* What the renderer reads each frame (owned by the engine). */
  gait_transform root;
  gait_transform* local_pose;
  gait_mat4* model_pose;
  gait_vec2 capsule;          /* the engine's own position of the character */
  int footsteps;              /* plants seen in the events */
  unsigned char* save;        /* the quicksave */
  size_t save_size;
  gait_vec2 capsule_at_save;
} entity;

typedef struct engine {
  gait_asset* asset;
  gait_asset_info info;
  entity entities[ENTITIES];
  char message[512];
  gait_error err;
} engine;

static void engine_log(gait_log_level level, const char* message, void* user_data) {
  (void)user_data;
  fprintf(stderr, "[gait%s] %s\n", level == GAIT_LOG_LEVEL_ERROR ? " error" :
                                   level == GAIT_LOG_LEVEL_WARNING ? " warning" : "",
          message);
}

static int check(engine* e, gait_result r, const char* what) {
  if (r == GAIT_RESULT_OK) return 1;
  fprintf(stderr, "c_embed: %s: %s\n  %s\n", what, gait_result_string(r), e->message);
  return 0;
}

static int load_asset(engine* e, const char* asset_path, const char* source_path) {
  gait_result r;
  if (asset_path) {
    gait_asset_load_desc d;
    memset(&d, 0, sizeof d);
    d.path = asset_path;
    d.logger.func = engine_log;
    r = gait_asset_load(&d, &e->asset, &e->err);
  } else {
    gait_asset_bake_desc d;
    const float pi = 3.14159265f;
    memset(&d, 0, sizeof d);
    d.source_path = source_path; /* NULL: the built-in walker */
    d.box.turn.min = -pi;
    d.box.turn.max = pi;
    d.box.turn.count = 9;
    d.box.stride.min = 0.0f;
    d.box.stride.max = 2.5f;
    d.box.stride.count = 9;
    d.box.facing.min = -pi;
    d.box.facing.max = pi;
    d.box.facing.count = 5;
    d.box.cadence.min = 0.6f;
    d.box.cadence.max = 1.6f;
    d.box.cadence.count = 3;
    d.logger.func = engine_log;
    r = gait_asset_bake(&d, &e->asset, &e->err);
  }
  if (!check(e, r, asset_path ? "loading the asset" : "baking the asset")) return 0;
  memset(&e->info, 0, sizeof e->info);
  return check(e, gait_asset_get_info(e->asset, &e->info, &e->err), "asset info");
}

/* The square starts where the entity stands and turns left at each corner. */
static int spawn(engine* e, entity* en, const char* name, gait_vec2 at, float heading, float side) {
  gait_controller_desc cd;
  gait_path_follower_desc fd;
  const float fx = sinf(heading), fz = cosf(heading); /* forward on the ground */
  const float lx = fz, lz = -fx;                      /* left of forward (yaw +90 degrees) */
  memset(en, 0, sizeof *en);
  en->name = name;
  memset(&cd, 0, sizeof cd);
  cd.asset = e->asset;
  cd.start_position = at;
  cd.start_heading = heading;
  cd.root_motion = GAIT_ROOT_MOTION_PATH; /* the capsule follows the path, not the sway */
  en->capsule = at;
  if (!check(e, gait_controller_create(&cd, &en->controller, &e->err), "creating a controller"))
    return 0;
  memset(&fd, 0, sizeof fd);
  fd.speed = 1.0f;
  if (!check(e, gait_path_follower_create(&fd, &en->follower, &e->err), "creating a follower"))
    return 0;
  en->corners[0].x = at.x + side * fx;
  en->corners[0].z = at.z + side * fz;
  en->corners[1].x = en->corners[0].x + side * lx;
  en->corners[1].z = en->corners[0].z + side * lz;
  en->corners[2].x = at.x + side * lx;
  en->corners[2].z = at.z + side * lz;
  en->corners[3] = at;
  en->local_pose = (gait_transform*)malloc(sizeof(gait_transform) * (size_t)e->info.joint_count);
  en->model_pose = (gait_mat4*)malloc(sizeof(gait_mat4) * (size_t)e->info.joint_count);
  if (!en->local_pose || !en->model_pose) return 0;
  return check(e, gait_path_follower_set_path(en->follower, at, en->corners, CORNERS, &e->err),
               "setting the path");
}

/* One fixed update of every entity. */
static int update(engine* e, float dt) {
  gait_controller* controllers[ENTITIES];
  gait_tick_input inputs[ENTITIES];
  gait_result results[ENTITIES];
  int i;
  for (i = 0; i < ENTITIES; ++i) {
    entity* en = &e->entities[i];
    gait_follow_command cmd;
    if (!check(e, gait_path_follower_update(en->follower, en->controller, &cmd, &e->err), "follow"))
      return 0;
    if (cmd.arrived) {
      /* A lap is done once the character stands at the end: go again. */
      gait_controller_state s;
      memset(&s, 0, sizeof s);
      if (!check(e, gait_controller_get_state(en->controller, &s, &e->err), "state")) return 0;
      if (s.locomotion == GAIT_LOCOMOTION_STANDING) {
        ++en->laps;
        if (!check(e, gait_path_follower_set_path(en->follower, s.position, en->corners, CORNERS,
                                                  &e->err),
                   "next lap"))
          return 0;
      }
    }
    controllers[i] = en->controller;
    inputs[i].dt = dt;
    inputs[i].velocity = cmd.velocity;
    inputs[i].heading = cmd.heading;
  }
  if (!check(e, gait_controller_tick_batch(controllers, inputs, ENTITIES, results, &e->err),
             "tick"))
    return 0;
  /* Physics: the capsule moves by the root delta (a wall could stop it
   * here), and the controller is told where it really is. */
  for (i = 0; i < ENTITIES; ++i) {
    entity* en = &e->entities[i];
    gait_root_delta d;
    gait_foot_event events[32];
    int32_t n = 0, k;
    if (!check(e, gait_controller_get_root_delta(en->controller, &d, &e->err), "root delta") ||
        !check(e, gait_controller_get_events(en->controller, events, 32, &n, &e->err), "events"))
      return 0;
    en->capsule.x += d.translation.x;
    en->capsule.z += d.translation.z;
    if (!check(e, gait_controller_set_position(en->controller, en->capsule, &e->err), "sync"))
      return 0;
    for (k = 0; k < n; ++k) en->footsteps += events[k].type == GAIT_FOOT_EVENT_PLANT;
  }
  return 1;
}

/* Quicksave: every controller's state into the engine's own buffers. */
static int quicksave(engine* e) {
  int i;
  for (i = 0; i < ENTITIES; ++i) {
    entity* en = &e->entities[i];
    size_t size = 0;
    if (gait_controller_save_state(en->controller, NULL, 0, &size, &e->err) !=
        GAIT_RESULT_BUFFER_TOO_SMALL)
      return check(e, GAIT_RESULT_INTERNAL, "sizing the save");
    en->save = (unsigned char*)malloc(size);
    if (!en->save) return 0;
    if (!check(e, gait_controller_save_state(en->controller, en->save, size, &en->save_size,
                                             &e->err), "quicksave"))
      return 0;
    en->capsule_at_save = en->capsule;
  }
  return 1;
}

static int quickload(engine* e) {
  int i;
  for (i = 0; i < ENTITIES; ++i) {
    entity* en = &e->entities[i];
    gait_transform root;
    if (!check(e, gait_controller_load_state(en->controller, en->save, en->save_size, &e->err),
               "quickload") ||
        !check(e, gait_controller_get_root(en->controller, &root, &e->err), "root"))
      return 0;
    en->capsule.x = root.translation[0];
    en->capsule.z = root.translation[2];
    printf("%s restored from a %zu-byte save: at (%.2f, %.2f), saved at (%.2f, %.2f)\n", en->name,
           en->save_size, en->capsule.x, en->capsule.z, en->capsule_at_save.x,
           en->capsule_at_save.z);
    if (fabsf(en->capsule.x - en->capsule_at_save.x) > 1e-4f ||
        fabsf(en->capsule.z - en->capsule_at_save.z) > 1e-4f)
      return 0;
  }
  return 1;
}

/* What a renderer would read each frame. */
static int render(engine* e) {
  int i;
  for (i = 0; i < ENTITIES; ++i) {
    entity* en = &e->entities[i];
    int32_t n = 0;
    if (!check(e, gait_controller_get_root(en->controller, &en->root, &e->err), "root") ||
        !check(e, gait_controller_get_local_pose(en->controller, en->local_pose, e->info.joint_count,
                                                 &n, &e->err), "local pose") ||
        !check(e, gait_controller_get_model_pose(en->controller, en->model_pose, e->info.joint_count,
                                                 &n, &e->err), "model pose"))
      return 0;
  }
  return 1;
}

int main(int argc, char** argv) {
  static engine e;
  const char* asset_path = NULL;
  const char* source_path = NULL;
  float side = 2.0f, seconds = 30.0f;
  const float dt = 1.0f / 60.0f;
  int i, frame, frames, ok = 0;
  gait_vec2 a = {0.0f, 0.0f}, b = {5.0f, 0.0f};

  for (i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--asset") && i + 1 < argc) asset_path = argv[++i];
    else if (!strcmp(argv[i], "--source") && i + 1 < argc) source_path = argv[++i];
    else if (!strcmp(argv[i], "--side") && i + 1 < argc) side = (float)atof(argv[++i]);
    else if (!strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = (float)atof(argv[++i]);
    else {
      fprintf(stderr, "usage: %s [--asset FILE.gait | --source CLIP] [--side M] [--seconds S]\n",
              argv[0]);
      return 2;
    }
  }
  e.err.message = e.message;
  e.err.message_capacity = sizeof e.message;
  if (!load_asset(&e, asset_path, source_path)) goto shutdown;
  printf("asset: %d joints, %.2f m/s neutral speed, %d of %d samples usable\n",
         e.info.joint_count, e.info.neutral_speed, e.info.indexed_sample_count, e.info.sample_count);
  if (!spawn(&e, &e.entities[0], "alice", a, 0.0f, side) ||
      !spawn(&e, &e.entities[1], "bob", b, 1.5707963f, side)) /* bob starts facing +X */
    goto shutdown;
  {
    /* What the engine's memory budget sees. */
    size_t asset_bytes = 0, controller_bytes = 0, state_bytes = 0;
    if (!check(&e, gait_asset_get_memory_size(e.asset, &asset_bytes, &e.err), "asset memory") ||
        !check(&e, gait_controller_get_memory_size(e.entities[0].controller, &controller_bytes, &e.err),
               "controller memory"))
      goto shutdown;
    if (gait_controller_save_state(e.entities[0].controller, NULL, 0, &state_bytes, &e.err) !=
        GAIT_RESULT_BUFFER_TOO_SMALL) {
      fprintf(stderr, "c_embed: the state size query failed: %s\n", e.message);
      goto shutdown;
    }
    printf("memory: asset %lu bytes, controller %lu bytes, saved state %lu bytes\n",
           (unsigned long)asset_bytes, (unsigned long)controller_bytes, (unsigned long)state_bytes);
  }

  frames = (int)(seconds / dt);
  for (frame = 1; frame <= frames; ++frame) {
    if (!update(&e, dt) || !render(&e)) goto shutdown;
    if (frame == frames / 2 && !quicksave(&e)) goto shutdown;
    if (frame % 30 == 0) {
      printf("t=%6.2f", frame * dt);
      for (i = 0; i < ENTITIES; ++i) {
        const entity* en = &e.entities[i];
        printf("  %s (%6.2f, %6.2f) lap %d", en->name, en->root.translation[0],
               en->root.translation[2], en->laps);
      }
      printf("\n");
    }
  }
  for (i = 0; i < ENTITIES; ++i)
    printf("%s completed %d lap(s) of a %.1f m square in %d footsteps\n", e.entities[i].name,
           e.entities[i].laps, side, e.entities[i].footsteps);
  if (!quickload(&e)) goto shutdown;
  ok = 1;

shutdown:
  for (i = 0; i < ENTITIES; ++i) {
    gait_path_follower_destroy(e.entities[i].follower);
    gait_controller_destroy(e.entities[i].controller);
    free(e.entities[i].local_pose);
    free(e.entities[i].model_pose);
    free(e.entities[i].save);
  }
  gait_asset_destroy(e.asset);
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
