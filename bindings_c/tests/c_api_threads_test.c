/* Thread safety of the C API (gait.h, "Threads"): one asset shared by
 * controllers ticked on several threads at once.
 *
 * Eight controllers walk eight different commands for 600 ticks, first
 * one after another on this thread (the reference), then on four pthreads
 * at once (two controllers each, ticked with gait_controller_tick_batch),
 * while those threads also query the shared asset's envelope and create,
 * tick and destroy extra controllers of it. Every pose, root and state must
 * come out bit-identical to the reference: no shared mutable state leaks
 * between controllers, and the asset is never written. */
#define _POSIX_C_SOURCE 200809L

#include "gait.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "c_test_support.h"

#define CONTROLLERS 8
#define THREADS 4
#define PER_THREAD (CONTROLLERS / THREADS)
#define TICKS 600

typedef struct outputs {
  gait_controller_state state;
  gait_transform root;
  gait_transform local[MAX_JOINTS];
  gait_mat4 model[MAX_JOINTS];
} outputs;

static gait_asset* g_asset = NULL;
static outputs g_reference[CONTROLLERS];
static outputs g_concurrent[CONTROLLERS];
static pthread_barrier_t g_start;

/* Controller i's command at tick k: a slowly turning velocity, a facing and
 * a tick length that differ per controller (so that, whatever the asset can
 * do, their poses differ). */
static gait_tick_input command(int i, int k) {
  gait_tick_input in;
  const float dir = 0.4f * (float)i + 0.004f * (float)(k * (i % 3 + 1));
  const float speed = 0.4f + 0.15f * (float)i;
  in.dt = DT * (float)(1 + i % 3) * 0.5f;
  in.velocity.x = speed * sinf(dir);
  in.velocity.z = speed * cosf(dir);
  in.heading = dir + 0.1f * (float)(i % 2);
  if (k > TICKS - 40 && i % 4 == 0) in.velocity.x = in.velocity.z = 0.0f; /* some stop */
  return in;
}

static int record(const gait_controller* c, outputs* out) {
  int32_t n = 0, m = 0;
  memset(out, 0, sizeof *out);
  if (gait_controller_get_state(c, &out->state, NULL) != GAIT_RESULT_OK) return 0;
  if (gait_controller_get_root(c, &out->root, NULL) != GAIT_RESULT_OK) return 0;
  if (gait_controller_get_local_pose(c, out->local, MAX_JOINTS, &n, NULL) != GAIT_RESULT_OK) return 0;
  if (gait_controller_get_model_pose(c, out->model, MAX_JOINTS, &m, NULL) != GAIT_RESULT_OK) return 0;
  return n == m;
}

/* Controller i starts at its own place and heading. */
static gait_controller* make_placed_controller(int i) {
  gait_controller_desc d;
  gait_controller* c = NULL;
  memset(&d, 0, sizeof d);
  d.asset = g_asset;
  d.start_position.x = 2.0f * (float)i;
  d.start_position.z = -1.0f * (float)i;
  d.start_heading = 0.3f * (float)i;
  if (gait_controller_create(&d, &c, NULL) != GAIT_RESULT_OK) return NULL;
  return c;
}

typedef struct worker {
  int index;
  gait_controller* controllers[PER_THREAD];
  int errors;      /* failed calls */
  int not_finite;  /* ticks with a non-finite output */
  long queries;
} worker;

static void* run_worker(void* arg) {
  worker* w = (worker*)arg;
  gait_tick_input inputs[PER_THREAD];
  gait_result results[PER_THREAD];
  int k, j;
  pthread_barrier_wait(&g_start);
  for (k = 0; k < TICKS; ++k) {
    for (j = 0; j < PER_THREAD; ++j) inputs[j] = command(w->index * PER_THREAD + j, k);
    if (gait_controller_tick_batch(w->controllers, inputs, PER_THREAD, results, NULL) != GAIT_RESULT_OK)
      ++w->errors;
    for (j = 0; j < PER_THREAD; ++j)
      if (k % 16 == 0 && !controller_outputs_finite(w->controllers[j])) ++w->not_finite;
    /* Read-only use of the shared asset at the same time. */
    {
      gait_range r;
      gait_motion m;
      gait_motion_check mc;
      gait_asset_info info;
      const char* name = NULL;
      gait_result res = gait_asset_speed_range(g_asset, 0.1f * (float)(k % 7), &r, NULL);
      if (res != GAIT_RESULT_OK && res != GAIT_RESULT_NOT_FOUND) ++w->errors;
      m.speed = 0.1f * (float)(k % 13);
      m.turn_rate = 0.05f * (float)(k % 5);
      m.facing_offset = 0.0f;
      if (gait_asset_check_motion(g_asset, &m, &mc, NULL) != GAIT_RESULT_OK) ++w->errors;
      memset(&info, 0, sizeof info);
      if (gait_asset_get_info(g_asset, &info, NULL) != GAIT_RESULT_OK) ++w->errors;
      if (gait_asset_get_joint_name(g_asset, k % info.joint_count, &name, NULL) != GAIT_RESULT_OK)
        ++w->errors;
      w->queries += 4;
    }
    /* Controllers of the shared asset come and go on every thread. */
    if (k % 20 == w->index) {
      gait_controller* extra = make_placed_controller(k);
      gait_tick_input in = command(w->index, k);
      if (!extra || gait_controller_tick(extra, &in, NULL) != GAIT_RESULT_OK) ++w->errors;
      gait_controller_destroy(extra);
    }
  }
  return NULL;
}

int main(void) {
  gait_asset_bake_desc d;
  gait_controller* sequential[CONTROLLERS];
  gait_controller* parallel[CONTROLLERS];
  pthread_t threads[THREADS];
  worker workers[THREADS];
  gait_asset_info info;
  test_error e;
  int i, k, t, mismatched = 0;
  long queries = 0;

  test_error_init(&e);
  small_walker_bake_desc(&d);
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_bake(&d, &g_asset, &e.err));
  if (!g_asset) {
    fprintf(stderr, "bake: %s\n", e.text);
    return EXIT_FAILURE;
  }
  memset(&info, 0, sizeof info);
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(g_asset, &info, NULL));
  CHECK(info.joint_count <= MAX_JOINTS);

  /* Reference: one thread, one controller after another. */
  for (i = 0; i < CONTROLLERS; ++i) {
    sequential[i] = make_placed_controller(i);
    CHECK(sequential[i] != NULL);
    if (!sequential[i]) return test_summary("gait_c_api_threads_test");
    for (k = 0; k < TICKS; ++k) {
      gait_tick_input in = command(i, k);
      CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick(sequential[i], &in, NULL));
    }
    CHECK(record(sequential[i], &g_reference[i]));
    gait_controller_destroy(sequential[i]);
  }

  /* Concurrent: THREADS threads released together. */
  CHECK(pthread_barrier_init(&g_start, NULL, THREADS) == 0);
  for (i = 0; i < CONTROLLERS; ++i) {
    parallel[i] = make_placed_controller(i);
    CHECK(parallel[i] != NULL);
    if (!parallel[i]) return test_summary("gait_c_api_threads_test");
  }
  for (t = 0; t < THREADS; ++t) {
    memset(&workers[t], 0, sizeof workers[t]);
    workers[t].index = t;
    for (i = 0; i < PER_THREAD; ++i) workers[t].controllers[i] = parallel[t * PER_THREAD + i];
    CHECK(pthread_create(&threads[t], NULL, run_worker, &workers[t]) == 0);
  }
  for (t = 0; t < THREADS; ++t) {
    CHECK(pthread_join(threads[t], NULL) == 0);
    CHECK(workers[t].errors == 0);
    CHECK(workers[t].not_finite == 0);
    queries += workers[t].queries;
  }
  pthread_barrier_destroy(&g_start);

  for (i = 0; i < CONTROLLERS; ++i) {
    CHECK(record(parallel[i], &g_concurrent[i]));
    if (memcmp(&g_reference[i], &g_concurrent[i], sizeof(outputs)) != 0) ++mismatched;
    gait_controller_destroy(parallel[i]);
  }
  CHECK(mismatched == 0);
  /* The controllers really went different ways (the comparison is not of
   * identical copies). */
  CHECK(memcmp(&g_reference[1].root, &g_reference[2].root, sizeof(gait_transform)) != 0);
  CHECK(memcmp(g_reference[1].local, g_reference[2].local, sizeof g_reference[1].local) != 0);
  printf("%d controllers on %d threads, %d ticks each, %ld asset queries alongside: %d mismatches\n",
         CONTROLLERS, THREADS, TICKS, queries, mismatched);
  gait_asset_destroy(g_asset);
  return test_summary("gait_c_api_threads_test");
}
