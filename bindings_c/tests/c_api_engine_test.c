/* The C API around the tick, strict C99: root motion, footstep events,
 * saved state and clones, level of detail, memory through the hooks and
 * parallel batches; every new call's error paths. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "c_test_support.h"

/* Hooks that count bytes: each block carries its size in front. */
typedef struct byte_counter {
  long allocs;
  long frees;
  long live;
} byte_counter;

static void* bytes_alloc(size_t size, void* user) {
  byte_counter* b = (byte_counter*)user;
  size_t* p = (size_t*)malloc(size + 16);
  if (!p) return NULL;
  p[0] = size;
  b->allocs++;
  b->live += (long)size;
  return (char*)p + 16;
}

static void bytes_free(void* ptr, void* user) {
  byte_counter* b = (byte_counter*)user;
  size_t* p = (size_t*)((char*)ptr - 16);
  b->frees++;
  b->live -= (long)p[0];
  free(p);
}

static gait_allocator bytes_hooks(byte_counter* b) {
  gait_allocator a;
  a.alloc = bytes_alloc;
  a.free = bytes_free;
  a.user_data = b;
  return a;
}

static void walk(gait_controller* c, int ticks, float vx, float vz) {
  int i;
  for (i = 0; i < ticks; ++i) CHECK(tick(c, DT, vx, vz, atan2f(vx, vz)));
}

static void test_root_delta(void) {
  gait_root_delta d;
  gait_controller_desc desc;
  gait_controller* pelvis = make_controller(g_walker);
  gait_controller* path = NULL;
  gait_transform r0, r1;
  float sx = 0.0f, sz = 0.0f, worst_pelvis = 0.0f, worst_path = 0.0f;
  int i;
  CHECK(pelvis != NULL);
  memset(&desc, 0, sizeof desc);
  desc.asset = g_walker;
  desc.root_motion = GAIT_ROOT_MOTION_PATH;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&desc, &path, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_root_delta(NULL, &d, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_root_delta(pelvis, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root(path, &r0, NULL));
  for (i = 0; i < 480; ++i) {
    CHECK(tick(pelvis, DT, 0.0f, 1.2f, 0.0f));
    CHECK(tick(path, DT, 0.0f, 1.2f, 0.0f));
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root_delta(path, &d, NULL));
    sx += d.translation.x;
    sz += d.translation.z;
    if (i >= 180) {
      float a = fabsf(atan2f(d.translation.x, d.translation.z));
      if (a > worst_path) worst_path = a;
      CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root_delta(pelvis, &d, NULL));
      a = fabsf(atan2f(d.translation.x, d.translation.z));
      if (a > worst_pelvis) worst_pelvis = a;
    }
  }
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root(path, &r1, NULL));
  CHECK(fabsf(r0.translation[0] + sx - r1.translation[0]) < 1e-3f);
  CHECK(fabsf(r0.translation[2] + sz - r1.translation[2]) < 1e-3f);
  CHECK(worst_path < 0.25f * worst_pelvis);
  /* Not a root_motion. */
  desc.root_motion = 7;
  {
    gait_controller* bad = (gait_controller*)kSentinel;
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_create(&desc, &bad, NULL));
    CHECK(bad == (gait_controller*)kSentinel);
  }
  /* A caller of the 0.1 header passes the desc without root_motion. */
  {
    gait_controller* old = NULL;
    desc.root_motion = 0;
    desc.struct_size = (uint32_t)offsetof(gait_controller_desc, root_motion);
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&desc, &old, NULL));
    gait_controller_destroy(old);
    desc.struct_size = (uint32_t)offsetof(gait_controller_desc, root_motion) + 1;
    old = (gait_controller*)kSentinel;
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_create(&desc, &old, NULL));
  }
  gait_controller_destroy(pelvis);
  gait_controller_destroy(path);
}

static void test_set_position(void) {
  gait_controller* c = make_controller(g_walker);
  gait_transform before, after;
  gait_vec2 p;
  test_error e;
  CHECK(c != NULL);
  walk(c, 120, 0.0f, 1.0f);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root(c, &before, NULL));
  p.x = NAN;
  p.z = 0.0f;
  test_error_init(&e);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_set_position(c, p, &e.err));
  CHECK(strstr(e.text, "finite") != NULL);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root(c, &after, NULL));
  CHECK(memcmp(&before, &after, sizeof before) == 0);
  p.x = before.translation[0] + 0.05f;
  p.z = before.translation[2];
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_set_position(NULL, p, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_set_position(c, p, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root(c, &after, NULL));
  CHECK(fabsf(after.translation[0] - p.x) < 1e-5f && fabsf(after.translation[2] - p.z) < 1e-5f);
  walk(c, 60, 0.0f, 1.0f);
  CHECK(controller_outputs_finite(c));
  gait_controller_destroy(c);
}

static void test_events(void) {
  gait_controller* c = make_controller(g_walker);
  gait_foot_event ev[64];
  int32_t n = -1;
  int plants = 0, lifts = 0, i, k;
  CHECK(c != NULL);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_events(NULL, ev, 64, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_events(c, ev, 64, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_events(c, NULL, 4, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_events(c, ev, -1, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_events(c, NULL, 0, &n, NULL));
  CHECK(n == 0); /* standing */
  for (i = 0; i < 600; ++i) {
    CHECK(tick(c, DT, 0.0f, 1.2f, 0.0f));
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_events(c, ev, 64, &n, NULL));
    if (n > 0) {
      int32_t need = -1;
      CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL, gait_controller_get_events(c, ev, n - 1, &need, NULL));
      CHECK(need == n);
    }
    for (k = 0; k < n; ++k) {
      CHECK(ev[k].position[1] == 0.0f);
      CHECK(ev[k].time >= 0.0f && ev[k].time <= DT + 1e-6f);
      CHECK(ev[k].side == GAIT_SIDE_LEFT || ev[k].side == GAIT_SIDE_RIGHT);
      if (ev[k].type == GAIT_FOOT_EVENT_PLANT) {
        ++plants;
        CHECK(ev[k].phase == GAIT_FOOT_PHASE_LANDING);
      } else {
        ++lifts;
        CHECK(ev[k].type == GAIT_FOOT_EVENT_LIFT);
      }
    }
  }
  CHECK(plants >= 10 && lifts >= 10);
  gait_controller_destroy(c);
}

static void save(const gait_controller* c, unsigned char** blob, size_t* size) {
  *size = 0;
  CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL, gait_controller_save_state(c, NULL, 0, size, NULL));
  *blob = (unsigned char*)malloc(*size);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_save_state(c, *blob, *size, size, NULL));
}

/* a and b tick `ticks` random-ish commands and must show the same bits. */
static void tick_alike(gait_controller* a, gait_controller* b, int ticks, int seed) {
  static snapshot sa, sb;
  int i, same = 1;
  for (i = 0; i < ticks; ++i) {
    const float ang = 0.7f * sinf(0.013f * (float)(i + seed));
    const float sp = (i / 90 + seed) % 4 == 0 ? 0.0f : 1.1f;
    const float dt = i % 97 == 5 ? 0.4f : DT;
    CHECK(tick(a, dt, sp * sinf(ang), sp * cosf(ang), ang + ((i / 200) % 2 ? 0.8f : 0.0f)));
    CHECK(tick(b, dt, sp * sinf(ang), sp * cosf(ang), ang + ((i / 200) % 2 ? 0.8f : 0.0f)));
    take_snapshot(a, &sa);
    take_snapshot(b, &sb);
    same &= same_snapshot(&sa, &sb);
  }
  CHECK(same);
}

static void test_save_and_load_state(void) {
  gait_controller* a = make_controller(g_walker);
  gait_controller* b = make_controller(g_walker);
  unsigned char* blob = NULL;
  size_t size = 0, got = 0;
  test_error e;
  CHECK(a != NULL && b != NULL);
  tick_alike(a, a, 0, 0);
  walk(a, 200, 0.5f, 1.0f);
  walk(b, 77, -1.0f, 0.2f);
  /* Errors of save. */
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_save_state(NULL, NULL, 0, &got, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_save_state(a, NULL, 0, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_save_state(a, NULL, 8, &got, NULL));
  save(a, &blob, &size);
  CHECK(size > 40);
  {
    unsigned char small[16];
    got = 0;
    CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL,
                 gait_controller_save_state(a, small, sizeof small, &got, NULL));
    CHECK(got == size);
  }
  /* Errors of load: nothing changes. */
  {
    static snapshot before, after;
    unsigned char* bad = (unsigned char*)malloc(size);
    take_snapshot(b, &before);
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_load_state(NULL, blob, size, NULL));
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_load_state(b, NULL, size, NULL));
    test_error_init(&e);
    CHECK_RESULT(GAIT_RESULT_CORRUPT, gait_controller_load_state(b, blob, 10, &e.err));
    CHECK(strstr(e.text, "header") != NULL);
    memcpy(bad, blob, size);
    bad[0] = 'X';
    CHECK_RESULT(GAIT_RESULT_CORRUPT, gait_controller_load_state(b, bad, size, NULL));
    memcpy(bad, blob, size);
    bad[8] = 9;
    test_error_init(&e);
    CHECK_RESULT(GAIT_RESULT_UNSUPPORTED, gait_controller_load_state(b, bad, size, &e.err));
    CHECK(strstr(e.text, "version 9") != NULL);
    memcpy(bad, blob, size);
    bad[size / 2] ^= 0x10;
    test_error_init(&e);
    CHECK_RESULT(GAIT_RESULT_CORRUPT, gait_controller_load_state(b, bad, size, &e.err));
    CHECK(strstr(e.text, "checksum") != NULL);
    CHECK_RESULT(GAIT_RESULT_CORRUPT, gait_controller_load_state(b, blob, size - 1, NULL));
    take_snapshot(b, &after);
    CHECK(same_snapshot(&before, &after));
    free(bad);
  }
  /* Another asset: the frozen small asset of the file-format tests. */
  {
    gait_asset_load_desc ld;
    gait_asset* other = NULL;
    gait_controller* c = NULL;
    memset(&ld, 0, sizeof ld);
    ld.path = GAIT_C_FROZEN_ASSET;
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_load(&ld, &other, NULL));
    c = make_controller(other);
    CHECK(c != NULL);
    test_error_init(&e);
    CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_load_state(c, blob, size, &e.err));
    CHECK(strstr(e.text, "another asset") != NULL);
    gait_controller_destroy(c);
    gait_asset_destroy(other);
  }
  /* The round trip: b becomes a and ticks as it does. */
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_load_state(b, blob, size, NULL));
  {
    gait_root_delta d;
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root_delta(b, &d, NULL));
  }
  tick_alike(a, b, 1500, 3);
  free(blob);
  gait_controller_destroy(a);
  gait_controller_destroy(b);
}

static void test_clone(void) {
  gait_controller* a = make_controller(g_walker);
  gait_controller* b = (gait_controller*)kSentinel;
  byte_counter bc;
  gait_allocator half;
  size_t mem = 0;
  CHECK(a != NULL);
  walk(a, 150, 1.0f, 0.3f);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_clone(NULL, NULL, &b, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_clone(a, NULL, NULL, NULL));
  memset(&half, 0, sizeof half);
  half.alloc = bytes_alloc;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_clone(a, &half, &b, NULL));
  CHECK(b == (gait_controller*)kSentinel);
  memset(&bc, 0, sizeof bc);
  {
    gait_allocator hooks = bytes_hooks(&bc);
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_clone(a, &hooks, &b, NULL));
  }
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_memory_size(b, &mem, NULL));
  CHECK(bc.allocs >= 5);
  CHECK((long)mem >= bc.live - 64 && (long)mem <= bc.live + 64);
  tick_alike(a, b, 800, 5);
  CHECK(bc.live == (long)mem || labs(bc.live - (long)mem) <= 64);
  gait_controller_destroy(b);
  CHECK(bc.live == 0 && bc.allocs == bc.frees);
  gait_controller_destroy(a);
}

static void test_lod(void) {
  gait_controller* c = make_controller(g_walker);
  gait_lod lod;
  test_error e;
  int i, moved = 0;
  CHECK(c != NULL);
  memset(&lod, 0, sizeof lod);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_set_lod(NULL, &lod, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_set_lod(c, NULL, NULL));
  lod.struct_size = 3;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_set_lod(c, &lod, NULL));
  lod.struct_size = sizeof lod;
  lod.skip_leg_repair = 2;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_set_lod(c, &lod, NULL));
  lod.skip_leg_repair = 1;
  lod.tick_interval = NAN;
  test_error_init(&e);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_set_lod(c, &lod, &e.err));
  CHECK(strstr(e.text, "tick_interval") != NULL);
  lod.tick_interval = 1.5f;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_set_lod(c, &lod, NULL));
  lod.tick_interval = 0.1f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_set_lod(c, &lod, NULL));
  for (i = 0; i < 120; ++i) {
    gait_root_delta d;
    CHECK(tick(c, DT, 0.0f, 1.0f, 0.0f));
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root_delta(c, &d, NULL));
    moved += d.translation.z != 0.0f;
  }
  CHECK(moved >= 17 && moved <= 21);
  CHECK(controller_outputs_finite(c));
  gait_controller_destroy(c);
}

static void test_memory(void) {
  byte_counter bc;
  gait_controller_desc desc;
  gait_controller* c = NULL;
  size_t mem = 0, asset_mem = 0;
  memset(&bc, 0, sizeof bc);
  memset(&desc, 0, sizeof desc);
  desc.asset = g_walker;
  desc.allocator = bytes_hooks(&bc);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&desc, &c, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_memory_size(NULL, &mem, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_memory_size(c, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_memory_size(c, &mem, NULL));
  /* Everything the controller holds came through the hooks, and the size
   * reported is what they handed out (within the shared_ptr block's
   * bookkeeping the size estimates). */
  CHECK(bc.allocs >= 5);
  CHECK((long)mem >= bc.live - 64 && (long)mem <= bc.live + 64);
  {
    const long allocs = bc.allocs;
    unsigned char* blob = NULL;
    size_t size = 0;
    walk(c, 300, 0.0f, 0.0f);
    save(c, &blob, &size);
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_load_state(c, blob, size, NULL));
    CHECK(bc.allocs == allocs); /* ticks and state calls allocate nothing */
    free(blob);
  }
  gait_controller_destroy(c);
  CHECK(bc.live == 0 && bc.allocs == bc.frees);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_memory_size(NULL, &asset_mem, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_memory_size(g_walker, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_memory_size(g_walker, &asset_mem, NULL));
  /* At least the samples and the per-frame poses. */
  CHECK(asset_mem > (size_t)g_sample_count * sizeof(gait_params));
  /* A path follower's path goes through its hooks too. */
  {
    gait_path_follower_desc fd;
    gait_path_follower* f = NULL;
    gait_vec2 from = {0.0f, 0.0f}, pts[3] = {{1.0f, 1.0f}, {2.0f, 0.0f}, {3.0f, 3.0f}};
    memset(&bc, 0, sizeof bc);
    memset(&fd, 0, sizeof fd);
    fd.allocator = bytes_hooks(&bc);
    CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_create(&fd, &f, NULL));
    {
      const long allocs = bc.allocs;
      CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_set_path(f, from, pts, 3, NULL));
      CHECK(bc.allocs > allocs);
    }
    gait_path_follower_destroy(f);
    CHECK(bc.live == 0 && bc.allocs == bc.frees);
  }
}

static int g_jobs_run = 0;
static void run_jobs_in_reverse(int32_t count, gait_job_func job, void* data, void* user) {
  int32_t i;
  CHECK(user == &g_jobs_run);
  for (i = count - 1; i >= 0; --i) job(data, i);
  g_jobs_run += count;
}

static void test_tick_batch_parallel(void) {
  enum { kN = 40 };
  gait_controller* one[kN];
  gait_controller* two[kN];
  gait_controller* jobs[kN];
  gait_controller* pooled[kN];
  gait_controller* kept;
  gait_thread_pool* pool = NULL;
  gait_thread_pool_desc pd;
  gait_batch_desc pool_bd;
  gait_tick_input in[kN];
  gait_result results[kN];
  gait_batch_desc bd;
  test_error e;
  static snapshot sa, sb;
  int i, t, same = 1;
  for (i = 0; i < kN; ++i) {
    one[i] = make_controller(g_walker);
    two[i] = make_controller(g_walker);
    jobs[i] = make_controller(g_walker);
    pooled[i] = make_controller(g_walker);
  }
  memset(&bd, 0, sizeof bd);
  memset(&pd, 0, sizeof pd);
  pd.struct_size = sizeof pd;
  pd.threads = 2;
  CHECK_RESULT(GAIT_RESULT_OK, gait_thread_pool_create(&pd, &pool, NULL));
  memset(&pool_bd, 0, sizeof pool_bd);
  pool_bd.job_size = 6;
  CHECK_RESULT(GAIT_RESULT_OK, gait_thread_pool_get_job_system(pool, &pool_bd.jobs, NULL));
  for (t = 0; t < 150; ++t) {
    for (i = 0; i < kN; ++i) {
      const float a = 0.1f * (float)i + 0.02f * (float)t;
      in[i].dt = t % 40 == 3 ? 0.3f : DT;
      in[i].velocity.x = sinf(a);
      in[i].velocity.z = (i % 5 == 0 && t > 70) ? 0.0f : cosf(a);
      in[i].heading = a;
    }
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick_batch(one, in, kN, NULL, NULL));
    bd.struct_size = sizeof bd;
    bd.threads = 2;
    bd.job_size = 3;
    bd.jobs.run = NULL;
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick_batch_parallel(two, in, kN, NULL, &bd, NULL));
    bd.jobs.run = run_jobs_in_reverse;
    bd.jobs.user_data = &g_jobs_run;
    CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick_batch_parallel(jobs, in, kN, NULL, &bd, NULL));
    CHECK_RESULT(GAIT_RESULT_OK,
                 gait_controller_tick_batch_parallel(pooled, in, kN, NULL, &pool_bd, NULL));
  }
  gait_thread_pool_destroy(pool);
  CHECK(g_jobs_run == 150 * 14);
  for (i = 0; i < kN; ++i) {
    take_snapshot(one[i], &sa);
    take_snapshot(two[i], &sb);
    same &= same_snapshot(&sa, &sb);
    take_snapshot(jobs[i], &sb);
    same &= same_snapshot(&sa, &sb);
    take_snapshot(pooled[i], &sb);
    same &= same_snapshot(&sa, &sb);
  }
  CHECK(same);
  /* Errors. */
  bd.jobs.run = NULL;
  bd.struct_size = 5;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick_batch_parallel(two, in, kN, NULL, &bd, NULL));
  bd.struct_size = 0;
  bd.threads = 65;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick_batch_parallel(two, in, kN, NULL, &bd, NULL));
  bd.threads = 2;
  bd.job_size = -1;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick_batch_parallel(two, in, kN, NULL, &bd, NULL));
  bd.job_size = 0;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick_batch_parallel(NULL, in, kN, NULL, &bd, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick_batch_parallel(two, NULL, kN, NULL, &bd, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick_batch_parallel(NULL, NULL, 0, NULL, &bd, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_tick_batch_parallel(two, in, kN, NULL, NULL, NULL));
  /* Bad entries fail alone, with the first one's message. */
  kept = two[3];
  two[3] = NULL;
  in[7].dt = -1.0f;
  test_error_init(&e);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT,
               gait_controller_tick_batch_parallel(two, in, kN, results, &bd, &e.err));
  CHECK(strstr(e.text, "[3]") != NULL);
  CHECK(results[0] == GAIT_RESULT_OK && results[3] == GAIT_RESULT_INVALID_ARGUMENT &&
        results[7] == GAIT_RESULT_INVALID_ARGUMENT && results[8] == GAIT_RESULT_OK);
  two[3] = kept;
  for (i = 0; i < kN; ++i) {
    gait_controller_destroy(one[i]);
    gait_controller_destroy(two[i]);
    gait_controller_destroy(jobs[i]);
    gait_controller_destroy(pooled[i]);
  }
}

static int32_t g_pool_hits[300];
static void count_job(void* data, int32_t i) {
  (void)data;
  ++g_pool_hits[i]; /* each index is one job's alone */
}

static void test_thread_pool(void) {
  gait_thread_pool_desc pd;
  gait_thread_pool* pool = NULL;
  gait_job_system js;
  byte_counter bc;
  test_error e;
  int32_t i;
  int ok = 1;
  memset(&pd, 0, sizeof pd);
  memset(&bc, 0, sizeof bc);
  pd.struct_size = sizeof pd;
  pd.threads = 4;
  pd.allocator = bytes_hooks(&bc);
  CHECK_RESULT(GAIT_RESULT_OK, gait_thread_pool_create(&pd, &pool, NULL));
  CHECK(bc.allocs == 1 && bc.live > 0); /* the handle */
  CHECK_RESULT(GAIT_RESULT_OK, gait_thread_pool_get_job_system(pool, &js, NULL));
  CHECK(js.run != NULL);
  js.run(300, count_job, NULL, js.user_data);
  js.run(0, count_job, NULL, js.user_data);
  js.run(1, count_job, NULL, js.user_data);
  for (i = 0; i < 300; ++i) ok &= g_pool_hits[i] == (i == 0 ? 2 : 1);
  CHECK(ok);
  CHECK_RESULT(GAIT_RESULT_OK, gait_thread_pool_destroy(pool));
  CHECK(bc.live == 0 && bc.frees == 1);
  CHECK_RESULT(GAIT_RESULT_OK, gait_thread_pool_destroy(NULL));
  /* Errors, each with its field. */
  test_error_init(&e);
  pool = NULL;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_thread_pool_create(NULL, &pool, &e.err));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_thread_pool_create(&pd, NULL, &e.err));
  pd.threads = 0;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_thread_pool_create(&pd, &pool, &e.err));
  CHECK(strstr(e.text, "threads") != NULL);
  pd.threads = 65;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_thread_pool_create(&pd, &pool, &e.err));
  pd.threads = 1;
  pd.struct_size = 3;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_thread_pool_create(&pd, &pool, &e.err));
  CHECK(strstr(e.text, "struct_size") != NULL);
  pd.struct_size = 0;
  pd.allocator.free = NULL;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_thread_pool_create(&pd, &pool, &e.err));
  CHECK(strstr(e.text, "allocator") != NULL);
  CHECK(pool == NULL);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_thread_pool_get_job_system(NULL, &js, &e.err));
  /* A pool of one thread runs the jobs on the caller. */
  memset(&pd.allocator, 0, sizeof pd.allocator);
  CHECK_RESULT(GAIT_RESULT_OK, gait_thread_pool_create(&pd, &pool, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_thread_pool_get_job_system(pool, NULL, &e.err));
  CHECK_RESULT(GAIT_RESULT_OK, gait_thread_pool_get_job_system(pool, &js, NULL));
  js.run(5, count_job, NULL, js.user_data);
  CHECK(g_pool_hits[4] == 2 && g_pool_hits[5] == 1);
  gait_thread_pool_destroy(pool);
}

/* The turn side and the steering report: error paths, then what a tick
 * reports against what it was asked. */
static void test_steering(void) {
  gait_controller* c = make_controller(g_walker);
  gait_steering_report r;
  gait_controller_desc desc;
  gait_controller* capped = NULL;
  int i;
  CHECK(c != NULL);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT,
               gait_controller_set_turn_side(NULL, GAIT_TURN_SIDE_LEFT, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT,
               gait_controller_set_turn_side(c, 3, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT,
               gait_controller_set_turn_side(c, -1, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_set_turn_side(c, GAIT_TURN_SIDE_RIGHT, NULL));
  memset(&r, 0, sizeof r);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_steering(NULL, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_steering(c, NULL, NULL));
  r.struct_size = 5;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_steering(c, &r, NULL));
  CHECK(r.struct_size == 5); /* a failing call writes nothing */
  r.struct_size = 0;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_steering(c, &r, NULL));
  CHECK(r.struct_size == sizeof r);
  CHECK(r.asked_speed == 0.0f && r.speed_clamped == 0); /* before the first tick */
  /* Walking straight at 1 m/s: given as asked, nothing clamped. */
  for (i = 0; i < 240; ++i) CHECK(tick(c, DT, 0.0f, 1.0f, 0.0f));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_steering(c, &r, NULL));
  CHECK(r.asked_speed == 1.0f);
  CHECK(fabsf(r.given_speed - 1.0f) < 0.03f);
  CHECK(r.speed_clamped == 0 && r.turn_rate_clamped == 0 && r.heading_clamped == 0);
  /* A reversal turns right, as set, and asks more than max_turn_rate. */
  CHECK(tick(c, DT, 0.0f, -1.0f, 3.14159265f));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_steering(c, &r, NULL));
  CHECK(r.asked_turn_rate < -3.2f);
  CHECK(r.turn_rate_clamped == 1);
  /* A speed cap is a clamp. */
  memset(&desc, 0, sizeof desc);
  desc.asset = g_walker;
  desc.max_speed = 0.6f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&desc, &capped, NULL));
  for (i = 0; i < 240; ++i) CHECK(tick(capped, DT, 0.0f, 1.2f, 0.0f));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_steering(capped, &r, NULL));
  CHECK(r.asked_speed == 1.2f && r.speed_clamped == 1);
  CHECK(fabsf(r.given_speed - 0.6f) < 0.03f);
  /* Reset forgets the last tick. */
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_reset(capped, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_steering(capped, &r, NULL));
  CHECK(r.asked_speed == 0.0f && r.speed_clamped == 0);
  gait_controller_destroy(capped);
  gait_controller_destroy(c);
}

int main(void) {
  static const named_test tests[] = {
      {"root_delta", test_root_delta},
      {"set_position", test_set_position},
      {"events", test_events},
      {"save_and_load_state", test_save_and_load_state},
      {"clone", test_clone},
      {"lod", test_lod},
      {"memory", test_memory},
      {"tick_batch_parallel", test_tick_batch_parallel},
      {"thread_pool", test_thread_pool},
      {"steering", test_steering},
  };
  return run_walker_suite("gait_c_api_engine_tests", tests, sizeof tests / sizeof tests[0]);
}
