#include "c_test_support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int g_checks = 0;
int g_failures = 0;

gait_asset* g_walker = NULL;
gait_asset_info g_info;
gait_sample* g_samples = NULL;
int32_t g_sample_count = 0;

void* const kSentinel = (void*)&g_checks;

void test_error_init(test_error* e) {
  memset(e, 0, sizeof *e);
  e->err.message = e->text;
  e->err.message_capacity = sizeof e->text;
}

void small_walker_bake_desc(gait_asset_bake_desc* d) {
  memset(d, 0, sizeof *d);
  d->struct_size = sizeof *d;
  d->box.turn.min = -PI_F;
  d->box.turn.max = PI_F;
  d->box.turn.count = 9;
  d->box.stride.min = 0.0f;
  d->box.stride.max = 2.5f;
  d->box.stride.count = 9;
  d->box.facing.min = -PI_F;
  d->box.facing.max = PI_F;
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
        !isfinite(s.feet[i].ik_residual) ||
        !(s.feet[i].contact >= 0.0f && s.feet[i].contact <= 1.0f))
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

float wrap_angle(float a) {
  a = fmodf(a + PI_F, 2.0f * PI_F);
  if (a <= 0.0f) a += 2.0f * PI_F;
  return a - PI_F;
}

gait_controller* make_controller(const gait_asset* asset) {
  gait_controller_desc d;
  gait_controller* c = NULL;
  memset(&d, 0, sizeof d);
  d.asset = asset;
  if (gait_controller_create(&d, &c, NULL) != GAIT_RESULT_OK) return NULL;
  return c;
}

gait_path_follower* make_follower(void) {
  gait_path_follower_desc d;
  gait_path_follower* f = NULL;
  memset(&d, 0, sizeof d);
  if (gait_path_follower_create(&d, &f, NULL) != GAIT_RESULT_OK) return NULL;
  return f;
}

gait_controller_state get_state(const gait_controller* c) {
  gait_controller_state s;
  memset(&s, 0, sizeof s);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_state(c, &s, NULL));
  return s;
}

void take_snapshot(const gait_controller* c, snapshot* s) {
  int32_t n = 0;
  memset(s, 0, sizeof *s);
  s->state = get_state(c);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root(c, &s->root, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_local_pose(c, s->local, MAX_JOINTS, &s->joints, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_model_pose(c, s->model, MAX_JOINTS, &n, NULL));
  CHECK(n == s->joints);
}

int same_snapshot(const snapshot* a, const snapshot* b) {
  return memcmp(a, b, sizeof *a) == 0;
}

int tick(gait_controller* c, float dt, float vx, float vz, float heading) {
  gait_tick_input in;
  in.dt = dt;
  in.velocity.x = vx;
  in.velocity.z = vz;
  in.heading = heading;
  return gait_controller_tick(c, &in, NULL) == GAIT_RESULT_OK;
}

long file_size(const char* path) {
  FILE* f = fopen(path, "rb");
  long n;
  if (!f) return -1;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  fclose(f);
  return n;
}

int write_file(const char* path, const void* data, size_t size) {
  FILE* f = fopen(path, "wb");
  int ok;
  if (!f) return 0;
  ok = fwrite(data, 1, size, f) == size;
  return fclose(f) == 0 && ok;
}

void tmp_path(char* out, size_t cap, const char* name) {
  snprintf(out, cap, "%s/%s", GAIT_C_TEST_TMP, name);
}

unsigned char* read_file(const char* path, long* size) {
  FILE* f = fopen(path, "rb");
  unsigned char* data;
  *size = file_size(path);
  if (!f || *size <= 0) {
    if (f) fclose(f);
    return NULL;
  }
  data = (unsigned char*)malloc((size_t)*size);
  if (data && fread(data, 1, (size_t)*size, f) != (size_t)*size) {
    free(data);
    data = NULL;
  }
  fclose(f);
  return data;
}

void* counting_alloc(size_t size, void* user) {
  counting_allocator* a = (counting_allocator*)user;
  if (a->fail_from && a->allocs + 1 >= a->fail_from) return NULL;
  ++a->allocs;
  return malloc(size);
}

void counting_free(void* p, void* user) {
  counting_allocator* a = (counting_allocator*)user;
  ++a->frees;
  free(p);
}

gait_allocator hooks_of(counting_allocator* a) {
  gait_allocator h;
  h.alloc = counting_alloc;
  h.free = counting_free;
  h.user_data = a;
  return h;
}

static void capture_log(gait_log_level level, const char* message, void* user) {
  log_capture* c = (log_capture*)user;
  if ((int)level >= 0 && (int)level < 3) ++c->count[level];
  snprintf(c->last, sizeof c->last, "%s", message);
}

gait_logger logger_of(log_capture* c) {
  gait_logger l;
  l.func = capture_log;
  l.user_data = c;
  return l;
}

/* Builds the column-major matrix of a TRS transform. */
static void trs_to_mat(const gait_transform* t, float m[16]) {
  const float x = t->rotation[0], y = t->rotation[1], z = t->rotation[2], w = t->rotation[3];
  m[0] = (1 - 2 * (y * y + z * z)) * t->scale[0];
  m[1] = (2 * (x * y + w * z)) * t->scale[0];
  m[2] = (2 * (x * z - w * y)) * t->scale[0];
  m[3] = 0;
  m[4] = (2 * (x * y - w * z)) * t->scale[1];
  m[5] = (1 - 2 * (x * x + z * z)) * t->scale[1];
  m[6] = (2 * (y * z + w * x)) * t->scale[1];
  m[7] = 0;
  m[8] = (2 * (x * z + w * y)) * t->scale[2];
  m[9] = (2 * (y * z - w * x)) * t->scale[2];
  m[10] = (1 - 2 * (x * x + y * y)) * t->scale[2];
  m[11] = 0;
  m[12] = t->translation[0];
  m[13] = t->translation[1];
  m[14] = t->translation[2];
  m[15] = 1;
}

static void mat_mul(const float a[16], const float b[16], float out[16]) {
  int r, c, k;
  for (c = 0; c < 4; ++c)
    for (r = 0; r < 4; ++r) {
      float s = 0;
      for (k = 0; k < 4; ++k) s += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = s;
    }
}

void check_pose_consistent(const gait_controller* c) {
  gait_transform local[MAX_JOINTS];
  gait_mat4 model[MAX_JOINTS];
  int32_t parents[MAX_JOINTS], n = 0, j, k;
  const gait_asset* asset = NULL;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_asset(c, &asset, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_local_pose(c, local, MAX_JOINTS, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_model_pose(c, model, MAX_JOINTS, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_joint_parents(asset, parents, MAX_JOINTS, &n, NULL));
  for (j = 0; j < n; ++j) {
    float lm[16], want[16];
    float worst = 0.0f;
    trs_to_mat(&local[j], lm);
    if (parents[j] < 0) memcpy(want, lm, sizeof want);
    else mat_mul(model[parents[j]].m, lm, want);
    for (k = 0; k < 16; ++k) {
      const float d = fabsf(want[k] - model[j].m[k]);
      if (d > worst) worst = d;
    }
    CHECK(worst < 1e-4f);
  }
}

int have_data(const char* rel, char* out, size_t cap) {
  const char* env = getenv("GAIT_TEST_DATA");
  const char* ci = getenv("CI");
  snprintf(out, cap, "%s/%s", env && env[0] ? env : GAIT_C_TEST_DATA, rel);
  if (file_size(out) > 0) return 1;
  if (ci && strcmp(ci, "true") == 0) {
    ++g_checks;
    ++g_failures;
    fprintf(stderr, "test data %s is missing (CI=true: that is a failure)\n", out);
  } else {
    printf("  SKIPPED: test data %s not found (set GAIT_TEST_DATA)\n", out);
  }
  return 0;
}

void check_failure(gait_result expected, gait_result r, int output_untouched, const char* message,
                   const char* call, const char* what, const char* file, int line) {
  ++g_checks;
  if (r != expected || !output_untouched || message[0] == '\0') {
    ++g_failures;
    fprintf(stderr, "%s:%d: %s (%s) returned %s (message '%s'), expected %s\n", file, line, call,
            what, gait_result_string(r), message, gait_result_string(expected));
  }
}

void expect_bake_failure(gait_result expected, const gait_asset_bake_desc* d, const char* what,
                         const char* file, int line) {
  gait_asset* a = (gait_asset*)kSentinel;
  test_error e;
  gait_result r;
  test_error_init(&e);
  r = gait_asset_bake(d, &a, &e.err);
  check_failure(expected, r, a == (gait_asset*)kSentinel && e.err.result == r, e.text, "bake", what,
                file, line);
}

int run_walker_suite(const char* program, const named_test* tests, size_t count) {
  gait_asset_bake_desc d;
  test_error e;
  size_t i;
  int32_t n = 0;
  test_error_init(&e);
  small_walker_bake_desc(&d);
  if (gait_asset_bake(&d, &g_walker, &e.err) != GAIT_RESULT_OK) {
    fprintf(stderr, "cannot bake the built-in walker: %s\n", e.text);
    return EXIT_FAILURE;
  }
  memset(&g_info, 0, sizeof g_info);
  if (gait_asset_get_info(g_walker, &g_info, &e.err) != GAIT_RESULT_OK ||
      g_info.joint_count > MAX_JOINTS) {
    fprintf(stderr, "gait_asset_get_info: %s\n", e.text);
    return EXIT_FAILURE;
  }
  g_samples = (gait_sample*)malloc(sizeof(gait_sample) * (size_t)g_info.sample_count);
  if (!g_samples ||
      gait_asset_get_samples(g_walker, g_samples, g_info.sample_count, &n, &e.err) != GAIT_RESULT_OK) {
    fprintf(stderr, "gait_asset_get_samples: %s\n", e.text);
    return EXIT_FAILURE;
  }
  g_sample_count = n;
  printf("walker: %d joints, %d frames, %d samples, %d valid, %d indexed\n", g_info.joint_count,
         g_info.frame_count, g_info.sample_count, g_info.valid_sample_count,
         g_info.indexed_sample_count);
  for (i = 0; i < count; ++i) {
    const int before = g_failures;
    printf("[ RUN  ] %s\n", tests[i].name);
    fflush(stdout);
    tests[i].run();
    printf("[ %s ] %s\n", g_failures == before ? " OK " : "FAIL", tests[i].name);
  }
  free(g_samples);
  gait_asset_destroy(g_walker);
  return test_summary(program);
}
