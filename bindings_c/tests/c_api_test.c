/* The C API test suite (C99): the whole flow — bake the built-in walker,
 * save and load, query the envelope, create controllers, walk, read poses —
 * and every error path: NULL handles, bad struct sizes, undersized buffers,
 * bad files, NaN input. Each error returns its documented code and leaves
 * the objects usable.
 *
 * The assertions are on documented behaviour, not on a particular walker:
 * the envelope queries are checked against a brute-force evaluation of
 * their documented definition over gait_asset_get_samples(). */
/* mkfifo, mkdir and stat are POSIX: asked for before any header. */
#define _POSIX_C_SOURCE 200809L

#include "gait.h" /* first: the header compiles on its own */

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "c_test_support.h"

#define PI_F 3.14159265358979f
#define MAX_JOINTS 256
#define DT (1.0f / 60.0f)

static gait_asset* g_walker = NULL; /* baked once by main */
static gait_asset_info g_info;
static gait_sample* g_samples = NULL;
static int32_t g_sample_count = 0;

/* ---- helpers --------------------------------------------------------------- */

static void* const kSentinel = (void*)&g_checks; /* any non-NULL address */

static float wrap_angle(float a) {
  a = fmodf(a + PI_F, 2.0f * PI_F);
  if (a <= 0.0f) a += 2.0f * PI_F;
  return a - PI_F;
}

static gait_controller* make_controller(const gait_asset* asset) {
  gait_controller_desc d;
  gait_controller* c = NULL;
  memset(&d, 0, sizeof d);
  d.asset = asset;
  if (gait_controller_create(&d, &c, NULL) != GAIT_RESULT_OK) return NULL;
  return c;
}

static gait_path_follower* make_follower(void) {
  gait_path_follower_desc d;
  gait_path_follower* f = NULL;
  memset(&d, 0, sizeof d);
  if (gait_path_follower_create(&d, &f, NULL) != GAIT_RESULT_OK) return NULL;
  return f;
}

static gait_controller_state get_state(const gait_controller* c) {
  gait_controller_state s;
  memset(&s, 0, sizeof s);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_state(c, &s, NULL));
  return s;
}

/* Everything a controller shows, to compare bit for bit. */
typedef struct snapshot {
  gait_controller_state state;
  gait_transform root;
  int32_t joints;
  gait_transform local[MAX_JOINTS];
  gait_mat4 model[MAX_JOINTS];
} snapshot;

static void take_snapshot(const gait_controller* c, snapshot* s) {
  int32_t n = 0;
  memset(s, 0, sizeof *s);
  s->state = get_state(c);
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_root(c, &s->root, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_local_pose(c, s->local, MAX_JOINTS, &s->joints, NULL));
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_model_pose(c, s->model, MAX_JOINTS, &n, NULL));
  CHECK(n == s->joints);
}

static int same_snapshot(const snapshot* a, const snapshot* b) {
  return memcmp(a, b, sizeof *a) == 0;
}

static int tick(gait_controller* c, float dt, float vx, float vz, float heading) {
  gait_tick_input in;
  in.dt = dt;
  in.velocity.x = vx;
  in.velocity.z = vz;
  in.heading = heading;
  return gait_controller_tick(c, &in, NULL) == GAIT_RESULT_OK;
}

static long file_size(const char* path) {
  FILE* f = fopen(path, "rb");
  long n;
  if (!f) return -1;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  fclose(f);
  return n;
}

static unsigned char* read_file(const char* path, long* size) {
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

static int write_file(const char* path, const void* data, size_t size) {
  FILE* f = fopen(path, "wb");
  int ok;
  if (!f) return 0;
  ok = fwrite(data, 1, size, f) == size;
  return fclose(f) == 0 && ok;
}

static void tmp_path(char* out, size_t cap, const char* name) {
  snprintf(out, cap, "%s/%s", GAIT_C_TEST_TMP, name);
}

/* Counting hooks. */
typedef struct counting_allocator {
  long allocs;
  long frees;
  long fail_from; /* allocation number from which alloc returns NULL; 0 = never */
} counting_allocator;

static void* counting_alloc(size_t size, void* user) {
  counting_allocator* a = (counting_allocator*)user;
  if (a->fail_from && a->allocs + 1 >= a->fail_from) return NULL;
  ++a->allocs;
  return malloc(size);
}

static void counting_free(void* p, void* user) {
  counting_allocator* a = (counting_allocator*)user;
  ++a->frees;
  free(p);
}

static gait_allocator hooks_of(counting_allocator* a) {
  gait_allocator h;
  h.alloc = counting_alloc;
  h.free = counting_free;
  h.user_data = a;
  return h;
}

typedef struct log_capture {
  int count[3];
  char last[1024];
} log_capture;

static void capture_log(gait_log_level level, const char* message, void* user) {
  log_capture* c = (log_capture*)user;
  if ((int)level >= 0 && (int)level < 3) ++c->count[level];
  snprintf(c->last, sizeof c->last, "%s", message);
}

static gait_logger logger_of(log_capture* c) {
  gait_logger l;
  l.func = capture_log;
  l.user_data = c;
  return l;
}

/* ---- version and results ------------------------------------------------- */

static void test_version(void) {
  char expect[32];
  CHECK(GAIT_VERSION_MAJOR == GAIT_C_EXPECT_MAJOR);
  CHECK(GAIT_VERSION_MINOR == GAIT_C_EXPECT_MINOR);
  CHECK(GAIT_VERSION_PATCH == GAIT_C_EXPECT_PATCH);
  CHECK(gait_get_version() == GAIT_VERSION);
  CHECK(GAIT_VERSION == GAIT_MAKE_VERSION(GAIT_C_EXPECT_MAJOR, GAIT_C_EXPECT_MINOR, GAIT_C_EXPECT_PATCH));
  snprintf(expect, sizeof expect, "%d.%d.%d", GAIT_C_EXPECT_MAJOR, GAIT_C_EXPECT_MINOR,
           GAIT_C_EXPECT_PATCH);
  CHECK(strcmp(GAIT_VERSION_STRING, expect) == 0);
}

static void test_result_strings(void) {
  static const struct {
    gait_result r;
    const char* name;
  } names[] = {{GAIT_RESULT_OK, "GAIT_RESULT_OK"},
               {GAIT_RESULT_INVALID_ARGUMENT, "GAIT_RESULT_INVALID_ARGUMENT"},
               {GAIT_RESULT_NOT_FOUND, "GAIT_RESULT_NOT_FOUND"},
               {GAIT_RESULT_PARSE_ERROR, "GAIT_RESULT_PARSE_ERROR"},
               {GAIT_RESULT_UNSUPPORTED, "GAIT_RESULT_UNSUPPORTED"},
               {GAIT_RESULT_IO_ERROR, "GAIT_RESULT_IO_ERROR"},
               {GAIT_RESULT_CORRUPT, "GAIT_RESULT_CORRUPT"},
               {GAIT_RESULT_OUT_OF_RANGE, "GAIT_RESULT_OUT_OF_RANGE"},
               {GAIT_RESULT_BUFFER_TOO_SMALL, "GAIT_RESULT_BUFFER_TOO_SMALL"},
               {GAIT_RESULT_OUT_OF_MEMORY, "GAIT_RESULT_OUT_OF_MEMORY"},
               {GAIT_RESULT_INTERNAL, "GAIT_RESULT_INTERNAL"}};
  size_t i;
  for (i = 0; i < sizeof names / sizeof names[0]; ++i) {
    const char* s = gait_result_string(names[i].r);
    CHECK(s != NULL);
    /* "NAME: description" */
    CHECK(strncmp(s, names[i].name, strlen(names[i].name)) == 0);
    CHECK(s[strlen(names[i].name)] == ':');
  }
  CHECK(strcmp(gait_result_string((gait_result)12345), "unknown gait_result") == 0);
}

/* The message buffer: truncation, NUL, full length, UTF-8, clearing. */
static void test_error_buffer(void) {
  char small[8];
  char path[256];
  gait_error err;
  gait_asset_load_desc d;
  gait_asset* a = NULL;
  size_t full;
  memset(&d, 0, sizeof d);
  /* "é" is two bytes (0xC3 0xA9). */
  snprintf(path, sizeof path, "%s/no_such_\xC3\xA9_file.gait", GAIT_C_TEST_TMP);
  d.path = path;

  /* NULL message: only result and length. */
  memset(&err, 0, sizeof err);
  CHECK_RESULT(GAIT_RESULT_NOT_FOUND, gait_asset_load(&d, &a, &err));
  CHECK(err.result == GAIT_RESULT_NOT_FOUND);
  full = err.message_length;
  CHECK(full > strlen(path));

  /* Truncated to capacity - 1 bytes plus NUL. */
  memset(small, 'x', sizeof small);
  err.message = small;
  err.message_capacity = sizeof small;
  CHECK_RESULT(GAIT_RESULT_NOT_FOUND, gait_asset_load(&d, &a, &err));
  CHECK(err.message_length == full);
  CHECK(strlen(small) == sizeof small - 1);
  CHECK(strncmp(small, "gait_as", 7) == 0);

  /* A cut inside "é" backs off to before it. */
  {
    char whole[512], cut[512];
    const char* e;
    size_t at;
    err.message = whole;
    err.message_capacity = sizeof whole;
    CHECK_RESULT(GAIT_RESULT_NOT_FOUND, gait_asset_load(&d, &a, &err));
    e = strstr(whole, "\xC3\xA9");
    CHECK(e != NULL);
    if (e) {
      at = (size_t)(e - whole); /* bytes before the character */
      err.message = cut;
      err.message_capacity = at + 2; /* room for its first byte only, then NUL */
      CHECK_RESULT(GAIT_RESULT_NOT_FOUND, gait_asset_load(&d, &a, &err));
      CHECK(strlen(cut) == at);
      CHECK(strncmp(cut, whole, at) == 0);
    }
  }

  /* Capacity 1: just the NUL. */
  small[0] = 'x';
  err.message = small;
  err.message_capacity = 1;
  CHECK_RESULT(GAIT_RESULT_NOT_FOUND, gait_asset_load(&d, &a, &err));
  CHECK(small[0] == '\0');

  /* Success clears it. */
  err.message_capacity = sizeof small;
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(g_walker, &g_info, &err));
  CHECK(err.result == GAIT_RESULT_OK);
  CHECK(err.message_length == 0);
  CHECK(small[0] == '\0');
  CHECK(a == NULL);
}

/* ---- bake ----------------------------------------------------------------- */

typedef struct progress_record {
  int calls;
  int last_done;
  int last_total;
  int went_back;
} progress_record;

static void record_progress(int32_t done, int32_t total, void* user) {
  progress_record* p = (progress_record*)user;
  if (done < p->last_done) p->went_back = 1;
  ++p->calls;
  p->last_done = done;
  p->last_total = total;
}

static void test_bake_walker(void) {
  gait_asset_bake_desc d;
  gait_asset* a = NULL;
  gait_asset_info info;
  progress_record prog;
  log_capture log;
  test_error e;
  memset(&prog, 0, sizeof prog);
  memset(&log, 0, sizeof log);
  test_error_init(&e);
  small_walker_bake_desc(&d);
  d.progress = record_progress;
  d.progress_user_data = &prog;
  d.logger = logger_of(&log);
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_bake(&d, &a, &e.err));
  if (!a) {
    fprintf(stderr, "bake failed: %s\n", e.text);
    return;
  }
  memset(&info, 0, sizeof info);
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(a, &info, NULL));
  CHECK(info.struct_size == sizeof info);
  /* No refinement was asked: exactly the grid. */
  CHECK(info.sample_count == 9 * 9 * 5 * 3);
  CHECK(info.box.turn.count == 9 && info.box.stride.count == 9 && info.box.facing.count == 5 &&
        info.box.cadence.count == 3 && info.box.refine_levels == 0);
  CHECK(info.box.stride.min == 0.0f && info.box.stride.max == 2.5f);
  CHECK(info.indexed_sample_count > 0);
  CHECK(info.indexed_sample_count <= info.valid_sample_count);
  CHECK(info.valid_sample_count <= info.sample_count);
  CHECK(info.joint_count > 0 && info.frame_count > 0 && info.fps > 0.0f);
  CHECK(fabsf(info.cycle_duration - (float)info.frame_count / info.fps) < 1e-4f);
  CHECK(fabsf(info.neutral_speed - info.cycle_length / info.cycle_duration) < 1e-4f);
  /* Defaults filled in. */
  CHECK(info.index.min_quality == 0.5f && info.index.neighbours == 16 &&
        info.index.quality_weight == 0.25f && info.index.stride_weight == 1.5f);
  /* Progress: reported, never backwards, finishing at the total. */
  CHECK(prog.calls > 0);
  CHECK(!prog.went_back);
  CHECK(prog.last_done == prog.last_total && prog.last_total == info.sample_count);
  /* The logger heard what was baked, at INFO, and no error. */
  CHECK(log.count[GAIT_LOG_LEVEL_INFO] >= 1);
  CHECK(log.count[GAIT_LOG_LEVEL_ERROR] == 0);
  CHECK(gait_asset_destroy(a) == GAIT_RESULT_OK);
}

/* Runs a bake that must fail with `expected`, leaving *out alone. */
static void expect_bake_failure(gait_result expected, const gait_asset_bake_desc* d,
                                const char* what, int line) {
  gait_asset* a = (gait_asset*)kSentinel;
  test_error e;
  gait_result r;
  test_error_init(&e);
  r = gait_asset_bake(d, &a, &e.err);
  ++g_checks;
  if (r != expected || a != (gait_asset*)kSentinel || e.err.result != r || e.text[0] == '\0') {
    ++g_failures;
    fprintf(stderr, "%s:%d: bake (%s) returned %s (message '%s'), expected %s\n", __FILE__, line,
            what, gait_result_string(r), e.text, gait_result_string(expected));
  }
}
#define EXPECT_BAKE_FAILURE(expected, desc, what) expect_bake_failure(expected, desc, what, __LINE__)

static void test_bake_errors(void) {
  gait_asset_bake_desc d;
  gait_asset* a = (gait_asset*)kSentinel;
  char path[512];
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_bake(NULL, &a, NULL));
  small_walker_bake_desc(&d);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_bake(&d, NULL, NULL));
  CHECK(a == (gait_asset*)kSentinel);

  small_walker_bake_desc(&d);
  d.struct_size = sizeof d + 4;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "struct_size too big");
  d.struct_size = 8;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "struct_size too small");

  small_walker_bake_desc(&d);
  d.allocator.alloc = counting_alloc; /* free missing */
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "allocator without free");

  small_walker_bake_desc(&d);
  d.box.turn.count = -1;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "negative axis count");
  small_walker_bake_desc(&d);
  d.box.stride.min = 3.0f; /* > max 2.5 */
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "axis min > max");
  small_walker_bake_desc(&d);
  d.box.facing.max = (float)NAN;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "NaN axis");
  small_walker_bake_desc(&d);
  d.box.cadence.min = 0.0f;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "cadence 0");
  small_walker_bake_desc(&d);
  d.box.refine_levels = 9;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_OUT_OF_RANGE, &d, "refine_levels 9");
  small_walker_bake_desc(&d);
  d.threads = -2;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "threads -2");
  small_walker_bake_desc(&d);
  d.bvh_scale = -1.0f;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "bvh_scale -1");
  small_walker_bake_desc(&d);
  d.bvh_up = (gait_up_axis)9;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "bvh_up 9");
  small_walker_bake_desc(&d);
  d.index.min_quality = 1.5f;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_OUT_OF_RANGE, &d, "min_quality 1.5");
  d.index.min_quality = (float)NAN;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "min_quality NaN");
  small_walker_bake_desc(&d);
  d.index.neighbours = 65;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_OUT_OF_RANGE, &d, "neighbours 65");
  small_walker_bake_desc(&d);
  d.index.quality_weight = (float)INFINITY;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "quality_weight inf");
  small_walker_bake_desc(&d);
  d.index.stride_weight = (float)NAN;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "stride_weight NaN");

  /* Files. */
  small_walker_bake_desc(&d);
  tmp_path(path, sizeof path, "missing.bvh");
  d.source_path = path;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_NOT_FOUND, &d, "missing file");
  tmp_path(path, sizeof path, "clip.txt");
  CHECK(write_file(path, "walk\n", 5));
  EXPECT_BAKE_FAILURE(GAIT_RESULT_UNSUPPORTED, &d, "unknown extension");
  tmp_path(path, sizeof path, "broken.bvh");
  CHECK(write_file(path, "HIERARCHY\nROOT Hips\n{ garbage", 29));
  EXPECT_BAKE_FAILURE(GAIT_RESULT_PARSE_ERROR, &d, "malformed BVH");
  tmp_path(path, sizeof path, "broken.glb");
  CHECK(write_file(path, "glTF\x02\0\0\0garbage", 15));
  EXPECT_BAKE_FAILURE(GAIT_RESULT_PARSE_ERROR, &d, "malformed GLB");

  /* Legs. */
  small_walker_bake_desc(&d);
  d.legs = "garbage";
  EXPECT_BAKE_FAILURE(GAIT_RESULT_PARSE_ERROR, &d, "malformed legs spec");
  d.legs = "hips=NoSuchJoint";
  EXPECT_BAKE_FAILURE(GAIT_RESULT_NOT_FOUND, &d, "legs name a missing joint");

  /* A box where nothing is walkable: no sample qualifies. */
  small_walker_bake_desc(&d);
  d.box.turn.count = 1;
  d.box.turn.min = d.box.turn.max = 0.0f;
  d.box.stride.min = 40.0f;
  d.box.stride.max = 41.0f;
  d.box.stride.count = 2;
  d.box.facing.count = 1;
  d.box.facing.min = d.box.facing.max = 0.0f;
  d.box.cadence.count = 1;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_NOT_FOUND, &d, "nothing valid");

}

/* ---- save and load ---------------------------------------------------------- */

static void expect_load_failure(gait_result expected, const gait_asset_load_desc* d, const char* what,
                                int line) {
  gait_asset* a = (gait_asset*)kSentinel;
  test_error e;
  gait_result r;
  test_error_init(&e);
  r = gait_asset_load(d, &a, &e.err);
  ++g_checks;
  if (r != expected || a != (gait_asset*)kSentinel || e.text[0] == '\0') {
    ++g_failures;
    fprintf(stderr, "%s:%d: load (%s) returned %s (message '%s'), expected %s\n", __FILE__, line,
            what, gait_result_string(r), e.text, gait_result_string(expected));
  }
}
#define EXPECT_LOAD_FAILURE(expected, desc, what) expect_load_failure(expected, desc, what, __LINE__)

static void test_save_and_load(void) {
  char path[512], bad[512];
  gait_asset_load_desc d;
  gait_asset* a = NULL;
  gait_asset_info info;
  unsigned char* bytes;
  long size = 0;
  test_error e;
  test_error_init(&e);

  tmp_path(path, sizeof path, "walker.gait");
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_save(g_walker, path, &e.err));
  CHECK(file_size(path) > 28);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_save(NULL, path, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_save(g_walker, NULL, NULL));
  tmp_path(bad, sizeof bad, "no_such_dir/walker.gait");
  CHECK_RESULT(GAIT_RESULT_IO_ERROR, gait_asset_save(g_walker, bad, &e.err));

  /* From the file: the same asset. */
  memset(&d, 0, sizeof d);
  d.path = path;
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_load(&d, &a, &e.err));
  if (a) {
    memset(&info, 0, sizeof info);
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(a, &info, NULL));
    CHECK(info.sample_count == g_info.sample_count);
    CHECK(info.valid_sample_count == g_info.valid_sample_count);
    CHECK(info.indexed_sample_count == g_info.indexed_sample_count);
    CHECK(info.joint_count == g_info.joint_count);
    CHECK(info.frame_count == g_info.frame_count);
    CHECK(info.neutral_speed == g_info.neutral_speed);
    CHECK(memcmp(&info.box, &g_info.box, sizeof info.box) == 0);
    gait_asset_destroy(a);
    a = NULL;
  }
  /* min_quality decides what is indexed: exactly the valid samples at or
   * above it; none is NOT_FOUND. */
  {
    int32_t i, want = 0;
    for (i = 0; i < g_sample_count; ++i)
      want += g_samples[i].reason == GAIT_DISCARD_NONE && g_samples[i].quality >= 0.9f;
    d.index.min_quality = 0.9f;
    CHECK_RESULT(want ? GAIT_RESULT_OK : GAIT_RESULT_NOT_FOUND, gait_asset_load(&d, &a, &e.err));
    if (a) {
      memset(&info, 0, sizeof info);
      CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(a, &info, NULL));
      CHECK(info.index.min_quality == 0.9f);
      CHECK(info.indexed_sample_count == want);
      gait_asset_destroy(a);
      a = NULL;
    }
    /* 1e-6 admits every valid sample. */
    d.index.min_quality = 1e-6f;
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_load(&d, &a, &e.err));
    if (a) {
      memset(&info, 0, sizeof info);
      CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(a, &info, NULL));
      CHECK(info.indexed_sample_count == g_info.valid_sample_count);
      gait_asset_destroy(a);
      a = NULL;
    }
  }
  d.index.min_quality = 0.0f;

  /* From memory. */
  bytes = read_file(path, &size);
  CHECK(bytes != NULL);
  if (bytes) {
    memset(&d, 0, sizeof d);
    d.data = bytes;
    d.size = (size_t)size;
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_load(&d, &a, &e.err));
    if (a) {
      memset(&info, 0, sizeof info);
      CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(a, &info, NULL));
      CHECK(info.sample_count == g_info.sample_count);
      gait_asset_destroy(a);
      a = NULL;
    }
    /* Bad files, each its own code. */
    d.size = 20;
    EXPECT_LOAD_FAILURE(GAIT_RESULT_CORRUPT, &d, "truncated header");
    d.size = (size_t)size - 1;
    EXPECT_LOAD_FAILURE(GAIT_RESULT_CORRUPT, &d, "truncated payload");
    d.size = (size_t)size;
    bytes[size / 2] ^= 0x5A;
    EXPECT_LOAD_FAILURE(GAIT_RESULT_CORRUPT, &d, "flipped payload byte (hash)");
    bytes[size / 2] ^= 0x5A;
    bytes[0] = 'X';
    EXPECT_LOAD_FAILURE(GAIT_RESULT_CORRUPT, &d, "bad tag");
    bytes[0] = 'G';
    bytes[4] = 99; /* version 99, little-endian */
    EXPECT_LOAD_FAILURE(GAIT_RESULT_UNSUPPORTED, &d, "newer version");
    bytes[4] = 1;
    /* The same bad bytes as a file. */
    tmp_path(bad, sizeof bad, "corrupt.gait");
    bytes[size / 2] ^= 0x5A;
    CHECK(write_file(bad, bytes, (size_t)size));
    bytes[size / 2] ^= 0x5A;
    memset(&d, 0, sizeof d);
    d.path = bad;
    EXPECT_LOAD_FAILURE(GAIT_RESULT_CORRUPT, &d, "corrupt file");
    free(bytes);
  }
  memset(&d, 0, sizeof d);
  tmp_path(bad, sizeof bad, "does_not_exist.gait");
  d.path = bad;
  EXPECT_LOAD_FAILURE(GAIT_RESULT_NOT_FOUND, &d, "missing file");
  d.path = GAIT_C_TEST_TMP;
  EXPECT_LOAD_FAILURE(GAIT_RESULT_IO_ERROR, &d, "a directory");
  tmp_path(bad, sizeof bad, "clip.txt");
  CHECK(write_file(bad, "walk\n", 5));
  d.path = bad;
  EXPECT_LOAD_FAILURE(GAIT_RESULT_CORRUPT, &d, "not an asset");
  d.path = NULL;
  EXPECT_LOAD_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "neither path nor data");
  d.path = "";
  EXPECT_LOAD_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "empty path");
  d.path = path;
  d.struct_size = 1;
  EXPECT_LOAD_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "struct_size 1");
  d.struct_size = 0;
  d.index.neighbours = -1;
  EXPECT_LOAD_FAILURE(GAIT_RESULT_OUT_OF_RANGE, &d, "neighbours -1");
  d.index.neighbours = 0;
  d.index.min_quality = -0.5f;
  EXPECT_LOAD_FAILURE(GAIT_RESULT_OUT_OF_RANGE, &d, "min_quality -0.5");
  d.index.min_quality = 0.0f;
  d.allocator.free = counting_free;
  EXPECT_LOAD_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "free without alloc");
  d.allocator.free = NULL;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_load(NULL, &a, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_load(&d, NULL, NULL));

  /* The frozen version-1 file of the format tests still loads. */
  memset(&d, 0, sizeof d);
  d.path = GAIT_C_FROZEN_ASSET;
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_load(&d, &a, &e.err));
  if (a) {
    memset(&info, 0, sizeof info);
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(a, &info, NULL));
    CHECK(info.joint_count > 0 && info.sample_count > 0);
    gait_asset_destroy(a);
  }
}

/* FNV-1a 64 of the payload, stored at byte 20 (gait/runtime/asset_file.h), so
 * that a mutated payload gets past the hash and reaches the parser. */
static void rehash(unsigned char* bytes, size_t size) {
  uint64_t h = 14695981039346656037ULL;
  size_t i;
  for (i = 28; i < size; ++i) {
    h ^= bytes[i];
    h *= 1099511628211ULL;
  }
  for (i = 0; i < 8; ++i) bytes[20 + i] = (unsigned char)(h >> (8 * i));
}

/* Any bytes: a documented code, never a crash; a loaded asset is usable. */
static void test_mutated_assets(void) {
  char path[512];
  long size = 0;
  unsigned char* original;
  unsigned char* bytes;
  uint32_t rng = 12345u;
  int i, k, loaded = 0, refused = 0;
  tmp_path(path, sizeof path, "walker.gait");
  original = read_file(path, &size);
  CHECK(original != NULL && size > 28);
  if (!original || size <= 28) return;
  bytes = (unsigned char*)malloc((size_t)size);
  for (i = 0; i < 300; ++i) {
    gait_asset_load_desc d;
    gait_asset* a = NULL;
    gait_result r;
    size_t n = (size_t)size;
    const int edits = 1 + i % 4;
    memcpy(bytes, original, (size_t)size);
    for (k = 0; k < edits; ++k) {
      rng = rng * 1664525u + 1013904223u;
      bytes[28 + (rng >> 8) % (uint32_t)(size - 28)] ^= (unsigned char)(1u + (rng & 0x7Fu));
    }
    if (i % 5 == 4) {
      rng = rng * 1664525u + 1013904223u;
      n = 28 + (rng >> 8) % (uint32_t)(size - 28); /* truncated */
      bytes[12] = (unsigned char)((n - 28) & 0xFF); /* and the size field agrees */
      bytes[13] = (unsigned char)(((n - 28) >> 8) & 0xFF);
      bytes[14] = (unsigned char)(((n - 28) >> 16) & 0xFF);
      bytes[15] = (unsigned char)(((n - 28) >> 24) & 0xFF);
    }
    rehash(bytes, n);
    memset(&d, 0, sizeof d);
    d.data = bytes;
    d.size = n;
    r = gait_asset_load(&d, &a, NULL);
    CHECK(r == GAIT_RESULT_OK || r == GAIT_RESULT_CORRUPT || r == GAIT_RESULT_UNSUPPORTED ||
          r == GAIT_RESULT_NOT_FOUND);
    if (r == GAIT_RESULT_OK) {
      gait_controller* c = make_controller(a);
      int t;
      ++loaded;
      CHECK(c != NULL);
      for (t = 0; c && t < 10; ++t) CHECK(tick(c, DT, 0.0f, 1.0f, 0.0f));
      if (c) CHECK(controller_outputs_finite(c));
      gait_controller_destroy(c);
      gait_asset_destroy(a);
    } else {
      CHECK(a == NULL);
      ++refused;
    }
  }
  printf("  300 mutated files: %d loaded, %d refused\n", loaded, refused);
  CHECK(refused > 0);
  free(bytes);
  free(original);
}

/* ---- joints ------------------------------------------------------------------- */

static void test_joints(void) {
  int32_t parents[MAX_JOINTS], n = -1, j, k;
  gait_transform rest[MAX_JOINTS];
  const char* name = NULL;
  const int32_t joints = g_info.joint_count;
  CHECK(joints <= MAX_JOINTS);

  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_joint_parents(g_walker, parents, MAX_JOINTS, &n, NULL));
  CHECK(n == joints);
  for (j = 0; j < n; ++j) {
    CHECK(parents[j] >= -1 && parents[j] < j);
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_joint_name(g_walker, j, &name, NULL));
    CHECK(name != NULL && name[0] != '\0');
    if (name) {
      CHECK_RESULT(GAIT_RESULT_OK, gait_asset_find_joint(g_walker, name, &k, NULL));
      CHECK(k == j);
    }
  }
  /* Undersized buffers: the needed count, nothing written. */
  n = -1;
  CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL, gait_asset_get_joint_parents(g_walker, NULL, 0, &n, NULL));
  CHECK(n == joints);
  for (j = 0; j < MAX_JOINTS; ++j) parents[j] = 777;
  n = -1;
  CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL,
               gait_asset_get_joint_parents(g_walker, parents, joints - 1, &n, NULL));
  CHECK(n == joints);
  CHECK(parents[0] == 777 && parents[joints - 2] == 777);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_joint_parents(g_walker, parents, -1, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_joint_parents(g_walker, NULL, 4, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_joint_parents(g_walker, parents, MAX_JOINTS, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_joint_parents(NULL, parents, MAX_JOINTS, &n, NULL));

  name = "untouched";
  CHECK_RESULT(GAIT_RESULT_OUT_OF_RANGE, gait_asset_get_joint_name(g_walker, -1, &name, NULL));
  CHECK_RESULT(GAIT_RESULT_OUT_OF_RANGE, gait_asset_get_joint_name(g_walker, joints, &name, NULL));
  CHECK(strcmp(name, "untouched") == 0);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_joint_name(g_walker, 0, NULL, NULL));
  k = 12345;
  CHECK_RESULT(GAIT_RESULT_NOT_FOUND, gait_asset_find_joint(g_walker, "NoSuchJoint", &k, NULL));
  CHECK(k == 12345);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_find_joint(g_walker, NULL, &k, NULL));

  /* The leg map points at real joints below the hips. */
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_joint_parents(g_walker, parents, MAX_JOINTS, &n, NULL));
  {
    const gait_leg_map* legs = &g_info.legs;
    int s;
    CHECK(legs->hips >= 0 && legs->hips < joints);
    for (s = 0; s < 2; ++s) {
      int32_t up = legs->upper[s], walk = legs->foot[s], steps = 0;
      CHECK(up >= 0 && up < joints && legs->lower[s] >= 0 && walk >= 0 && walk < joints);
      CHECK(parents[legs->lower[s]] == up || legs->lower[s] > up);
      /* foot -> ... -> upper -> ... -> hips */
      while (walk >= 0 && walk < joints && walk != legs->hips && steps++ < joints)
        walk = parents[walk];
      CHECK(walk == legs->hips);
    }
  }

  /* Rest pose: finite, unit rotations. */
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_rest_pose(g_walker, rest, MAX_JOINTS, &n, NULL));
  CHECK(n == joints);
  for (j = 0; j < n; ++j) {
    const float* q = rest[j].rotation;
    CHECK(fabsf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0f) < 1e-4f);
    CHECK(isfinite(rest[j].translation[0]) && isfinite(rest[j].translation[1]) &&
          isfinite(rest[j].translation[2]));
  }
  CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL, gait_asset_get_rest_pose(g_walker, rest, 1, &n, NULL));
  CHECK(n == joints);
}

/* ---- samples and the envelope -------------------------------------------------- */

static void test_samples(void) {
  int32_t i, n = -1, indexed = 0, valid = 0;
  gait_sample one;
  CHECK(g_samples != NULL && g_sample_count == g_info.sample_count);
  for (i = 0; i < g_sample_count; ++i) {
    const gait_sample* s = &g_samples[i];
    const int is_valid = s->reason == GAIT_DISCARD_NONE;
    valid += is_valid;
    indexed += s->indexed;
    CHECK(s->reason >= GAIT_DISCARD_NONE && s->reason <= GAIT_DISCARD_COLLISION);
    CHECK(s->quality >= 0.0f && s->quality <= 1.0f);
    /* Indexed exactly when valid with quality >= min_quality. */
    CHECK(s->indexed == (is_valid && s->quality >= g_info.index.min_quality));
    if (!is_valid) CHECK(s->quality == 0.0f);
  }
  CHECK(valid == g_info.valid_sample_count);
  CHECK(indexed == g_info.indexed_sample_count);
  /* The grid comes first, cadence fastest: sample 1 is the second cadence. */
  CHECK(g_samples[0].params.cadence == g_info.box.cadence.min);
  CHECK(g_samples[0].params.turn == g_info.box.turn.min);
  CHECK(g_samples[1].params.cadence > g_samples[0].params.cadence);
  CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL, gait_asset_get_samples(g_walker, &one, 1, &n, NULL));
  CHECK(n == g_sample_count);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_samples(NULL, &one, 1, &n, NULL));
}

static float ground_speed(const gait_outcome* o) { return hypotf(o->speed_along, o->speed_across); }

static int facing_ok(const gait_sample* s) {
  return fabsf(wrap_angle(s->outcome.facing_offset)) <= g_info.facing_tolerance;
}

static void test_envelope(void) {
  float w, v;
  gait_range r;
  test_error e;
  gait_asset_info* in = &g_info;
  const float dturn = (in->box.turn.max - in->box.turn.min) / (float)(in->box.turn.count - 1);
  const float dstride = (in->box.stride.max - in->box.stride.min) / (float)(in->box.stride.count - 1);
  const float dfacing = (in->box.facing.max - in->box.facing.min) / (float)(in->box.facing.count - 1);
  test_error_init(&e);

  /* The documented tolerances. */
  CHECK(fabsf(in->turn_rate_tolerance - 0.5f * dturn * in->box.cadence.max / in->cycle_duration) < 1e-4f);
  CHECK(fabsf(in->speed_tolerance - 0.5f * dstride * in->box.cadence.max * in->neutral_speed) < 1e-4f);
  CHECK(fabsf(in->facing_tolerance - (0.5f * dfacing < 0.25f ? 0.5f * dfacing : 0.25f)) < 1e-5f);
  CHECK(in->motion_tolerance > 0.0f);

  /* Speed range at a turn rate = brute force over the samples. */
  for (w = -4.0f; w <= 4.0f; w += 0.25f) {
    float lo = 0.0f, hi = 0.0f;
    int32_t count = 0, i;
    gait_result res;
    for (i = 0; i < g_sample_count; ++i) {
      const gait_sample* s = &g_samples[i];
      float sp;
      if (!s->indexed || !facing_ok(s) || fabsf(s->outcome.turn_rate - w) > in->turn_rate_tolerance)
        continue;
      sp = ground_speed(&s->outcome);
      lo = count ? (sp < lo ? sp : lo) : sp;
      hi = count ? (sp > hi ? sp : hi) : sp;
      ++count;
    }
    memset(&r, 0xFF, sizeof r);
    res = gait_asset_speed_range(g_walker, w, &r, &e.err);
    CHECK(res == (count ? GAIT_RESULT_OK : GAIT_RESULT_NOT_FOUND));
    CHECK(r.sample_count == count);
    CHECK(fabsf(r.min - lo) <= 1e-5f && fabsf(r.max - hi) <= 1e-5f);
    if (!count) CHECK(e.text[0] != '\0');
  }
  /* Turn-rate range at a speed. */
  for (v = 0.0f; v <= 3.0f; v += 0.125f) {
    float lo = 0.0f, hi = 0.0f;
    int32_t count = 0, i;
    gait_result res;
    for (i = 0; i < g_sample_count; ++i) {
      const gait_sample* s = &g_samples[i];
      float t;
      if (!s->indexed || !facing_ok(s) || fabsf(ground_speed(&s->outcome) - v) > in->speed_tolerance)
        continue;
      t = s->outcome.turn_rate;
      lo = count ? (t < lo ? t : lo) : t;
      hi = count ? (t > hi ? t : hi) : t;
      ++count;
    }
    memset(&r, 0xFF, sizeof r);
    res = gait_asset_turn_rate_range(g_walker, v, &r, NULL);
    CHECK(res == (count ? GAIT_RESULT_OK : GAIT_RESULT_NOT_FOUND));
    CHECK(r.sample_count == count);
    CHECK(fabsf(r.min - lo) <= 1e-5f && fabsf(r.max - hi) <= 1e-5f);
  }
  /* Errors. */
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_speed_range(g_walker, (float)NAN, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_speed_range(g_walker, (float)INFINITY, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_speed_range(NULL, 0.0f, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_speed_range(g_walker, 0.0f, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_turn_rate_range(g_walker, -1.0f, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_turn_rate_range(g_walker, (float)NAN, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_turn_rate_range(NULL, 1.0f, &r, NULL));
}

/* The index's normalized outcome distance (gait.h: 0.25 m/s, 0.5 rad/s,
 * 0.35 rad; facing compared as an angle). */
static float key_distance(float along, float across, float turn, float facing, const gait_outcome* o) {
  const float a = (along - o->speed_along) / 0.25f;
  const float b = (across - o->speed_across) / 0.25f;
  const float c = (turn - o->turn_rate) / 0.5f;
  const float d = wrap_angle(facing - o->facing_offset) / 0.35f;
  return sqrtf(a * a + b * b + c * c + d * d);
}

static void check_motion_against_brute_force(const gait_motion* m) {
  gait_motion_check out;
  const float along = m->speed * cosf(m->facing_offset);
  const float across = -m->speed * sinf(m->facing_offset);
  float best = 1e30f;
  int32_t i, best_i = -1;
  for (i = 0; i < g_sample_count; ++i) {
    float dist;
    if (!g_samples[i].indexed) continue;
    dist = key_distance(along, across, m->turn_rate, m->facing_offset, &g_samples[i].outcome);
    if (dist < best) {
      best = dist;
      best_i = i;
    }
  }
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_check_motion(g_walker, m, &out, NULL));
  CHECK(fabsf(out.distance - best) <= 1e-3f * (1.0f + best));
  CHECK(out.valid == (out.distance <= g_info.motion_tolerance));
  CHECK(out.sample >= 0 && out.sample < g_sample_count && g_samples[out.sample].indexed);
  if (out.sample >= 0 && out.sample < g_sample_count) {
    const gait_sample* s = &g_samples[out.sample];
    CHECK(fabsf(out.nearest.speed - ground_speed(&s->outcome)) < 1e-5f);
    CHECK(out.nearest.turn_rate == s->outcome.turn_rate);
    CHECK(fabsf(out.nearest.facing_offset - wrap_angle(s->outcome.facing_offset)) < 1e-5f);
    CHECK(out.quality == s->quality);
    (void)best_i;
  }
}

static void test_check_motion(void) {
  gait_motion m;
  gait_motion_check out;
  int32_t i, tried = 0;
  float v, w;
  /* A grid of asked motions. */
  for (v = 0.0f; v <= 2.5f; v += 0.5f)
    for (w = -1.5f; w <= 1.5f; w += 0.75f) {
      m.speed = v;
      m.turn_rate = w;
      m.facing_offset = 0.0f;
      check_motion_against_brute_force(&m);
      m.facing_offset = 1.2f;
      check_motion_against_brute_force(&m);
    }
  /* Every indexed sample's own motion is valid, at distance ~0. */
  for (i = 0; i < g_sample_count && tried < 50; ++i) {
    const gait_sample* s = &g_samples[i];
    float sp;
    if (!s->indexed) continue;
    sp = ground_speed(&s->outcome);
    m.speed = sp;
    m.turn_rate = s->outcome.turn_rate;
    /* The facing that reproduces along/across: the sample's own. */
    m.facing_offset = s->outcome.facing_offset;
    if (fabsf(cosf(m.facing_offset) * sp - s->outcome.speed_along) > 1e-3f ||
        fabsf(-sinf(m.facing_offset) * sp - s->outcome.speed_across) > 1e-3f)
      continue;
    ++tried;
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_check_motion(g_walker, &m, &out, NULL));
    CHECK(out.distance < 0.05f);
    CHECK(out.valid == 1);
  }
  CHECK(tried > 0);
  /* Far outside anything walkable. */
  m.speed = 40.0f;
  m.turn_rate = 0.0f;
  m.facing_offset = 0.0f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_check_motion(g_walker, &m, &out, NULL));
  CHECK(out.valid == 0);
  CHECK(out.distance > g_info.motion_tolerance);
  /* Errors. */
  m.speed = (float)NAN;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(g_walker, &m, &out, NULL));
  m.speed = -1.0f;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(g_walker, &m, &out, NULL));
  m.speed = 1.0f;
  m.facing_offset = (float)INFINITY;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(g_walker, &m, &out, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(g_walker, NULL, &out, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(g_walker, &m, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(NULL, &m, &out, NULL));
}

/* ---- controller ----------------------------------------------------------------- */

static void expect_create_failure(gait_result expected, const gait_controller_desc* d,
                                  const char* what, int line) {
  gait_controller* c = (gait_controller*)kSentinel;
  test_error e;
  gait_result r;
  test_error_init(&e);
  r = gait_controller_create(d, &c, &e.err);
  ++g_checks;
  if (r != expected || c != (gait_controller*)kSentinel || e.text[0] == '\0') {
    ++g_failures;
    fprintf(stderr, "%s:%d: controller (%s) returned %s ('%s'), expected %s\n", __FILE__, line,
            what, gait_result_string(r), e.text, gait_result_string(expected));
  }
}
#define EXPECT_CREATE_FAILURE(expected, desc, what) expect_create_failure(expected, desc, what, __LINE__)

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
  CHECK(gait_controller_destroy(NULL) == GAIT_RESULT_OK);
  CHECK(gait_asset_destroy(NULL) == GAIT_RESULT_OK);
  CHECK(gait_path_follower_destroy(NULL) == GAIT_RESULT_OK);
}

static void test_null_handles(void) {
  gait_transform t[4];
  gait_mat4 m[4];
  int32_t n;
  gait_controller_state s;
  gait_tick_input in;
  gait_follow_command cmd;
  gait_vec2 p = {0.0f, 0.0f};
  const gait_asset* a = NULL;
  gait_asset_info info;
  test_error e;
  gait_controller* c = make_controller(g_walker);
  gait_path_follower* f = make_follower();
  memset(&in, 0, sizeof in);
  memset(&s, 0, sizeof s);
  memset(&info, 0, sizeof info);
  test_error_init(&e);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_info(NULL, &info, &e.err));
  CHECK(strstr(e.text, "asset is NULL") != NULL);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_info(g_walker, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick(NULL, &in, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_tick(c, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_local_pose(NULL, t, 4, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_model_pose(NULL, m, 4, &n, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_root(NULL, t, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_root(c, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_state(NULL, &s, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_state(c, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_asset(NULL, &a, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_asset(c, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_reset(NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_teleport(NULL, p, 0.0f, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_set_path(NULL, p, &p, 1, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_set_target(NULL, p, p, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_update(NULL, c, &cmd, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_update(f, NULL, &cmd, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_update(f, c, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_step(NULL, c, DT, &cmd, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_step(f, NULL, DT, &cmd, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_path_follower_create(NULL, &f, NULL));
  /* Output structs with a wrong struct_size. */
  info.struct_size = 3;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_info(g_walker, &info, NULL));
  s.struct_size = 1;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_get_state(c, &s, NULL));
  /* The asset the controller came from. */
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_get_asset(c, &a, NULL));
  CHECK(a == g_walker);
  gait_controller_destroy(c);
  gait_path_follower_destroy(f);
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

/* model[j] = model[parent] * local[j]: the layouts (TRS, quaternion order,
 * column-major matrices) agree. */
static void check_pose_consistent(const gait_controller* c) {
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
      /* A lock stays put while the foot stays locked. */
      if (ft->locked && prev.feet[side].locked &&
          memcmp(ft->lock_position, prev.feet[side].lock_position, sizeof ft->lock_position) != 0)
        lock_moved = 1;
      /* A Supporting foot is on its lock, up to what IK reports missing. */
      if (ft->locked && ft->phase == GAIT_FOOT_PHASE_SUPPORTING) {
        const float dx = ft->ankle_position[0] - ft->lock_position[0];
        const float dy = ft->ankle_position[1] - ft->lock_position[1];
        const float dz = ft->ankle_position[2] - ft->lock_position[2];
        const float miss = sqrtf(dx * dx + dy * dy + dz * dz) - ft->ik_residual;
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
  tmp_path(path, sizeof path, "walker.gait");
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
  /* Ticks and queries allocate nothing through the hooks. */
  {
    const long before = asset_hooks.allocs + ctl_hooks.allocs + follower_hooks.allocs;
    gait_range r;
    gait_vec2 from = {0.0f, 0.0f}, to = {0.0f, 2.0f};
    CHECK_RESULT(GAIT_RESULT_OK, gait_path_follower_set_target(f, from, to, NULL));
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

/* ---- real clips (../shared/data) ------------------------------------------------- */

static int have_data(const char* rel, char* out, size_t cap) {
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


typedef struct named_test {
  const char* name;
  void (*run)(void);
} named_test;

/* ---- the header's word, row by row ------------------------------------------ */

/* A bake failure with a message containing `part` (and, when `absent` is not
 * NULL, not containing it). */
static void expect_bake_message(gait_result expected, const gait_asset_bake_desc* d,
                                const char* part, const char* absent, int line) {
  gait_asset* a = (gait_asset*)kSentinel;
  test_error e;
  gait_result r;
  test_error_init(&e);
  r = gait_asset_bake(d, &a, &e.err);
  ++g_checks;
  if (r != expected || a != (gait_asset*)kSentinel || !strstr(e.text, part) ||
      (absent && strstr(e.text, absent))) {
    ++g_failures;
    fprintf(stderr, "%s:%d: bake returned %s '%s', expected %s with '%s'%s%s\n", __FILE__, line,
            gait_result_string(r), e.text, gait_result_string(expected), part,
            absent ? " and without " : "", absent ? absent : "");
  }
}
#define EXPECT_BAKE_MESSAGE(expected, desc, part, absent) \
  expect_bake_message(expected, desc, part, absent, __LINE__)

static void test_header_rows(void) {
  char path[512], other[512], dir[512];
  gait_asset_bake_desc d;
  gait_asset_load_desc ld;
  gait_controller_desc cd;
  gait_controller* c = NULL;
  gait_asset* a = (gait_asset*)kSentinel;
  struct stat st;
  test_error e;
  long n;
  unsigned char* bytes;
  test_error_init(&e);

  /* gait_asset_save: "" is INVALID_ARGUMENT and says so. */
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_save(g_walker, "", &e.err));
  CHECK(strcmp(e.text, "gait_asset_save: path is empty") == 0);
  /* A FIFO (like a device) is refused with IO_ERROR and stays what it was. */
  tmp_path(path, sizeof path, "rows_fifo.gait");
  remove(path);
  CHECK(mkfifo(path, 0600) == 0);
  CHECK_RESULT(GAIT_RESULT_IO_ERROR, gait_asset_save(g_walker, path, &e.err));
  CHECK(stat(path, &st) == 0 && S_ISFIFO(st.st_mode));
  remove(path);
  /* A folder too; and a user's own "<name>.tmp" beside the target is never
   * touched (the temporary file is a fresh mkstemp name). */
  CHECK_RESULT(GAIT_RESULT_IO_ERROR, gait_asset_save(g_walker, GAIT_C_TEST_TMP, &e.err));
  tmp_path(path, sizeof path, "rows_keep.gait");
  tmp_path(other, sizeof other, "rows_keep.gait.tmp");
  CHECK(write_file(other, "mine", 4));
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_save(g_walker, path, &e.err));
  bytes = read_file(other, &n);
  CHECK(bytes && n == 4 && memcmp(bytes, "mine", 4) == 0);
  free(bytes);

  /* Index options: a non-finite number is INVALID_ARGUMENT (the result's
   * definition), a finite one out of range OUT_OF_RANGE. */
  memset(&ld, 0, sizeof ld);
  ld.path = path;
  ld.index.min_quality = (float)NAN;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_load(&ld, &a, &e.err));
  ld.index.min_quality = 1.5f;
  CHECK_RESULT(GAIT_RESULT_OUT_OF_RANGE, gait_asset_load(&ld, &a, &e.err));
  ld.index.min_quality = 0.0f;
  ld.index.quality_weight = (float)INFINITY;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_load(&ld, &a, &e.err));
  CHECK(a == (gait_asset*)kSentinel);

  /* A folder as the bake source is IO_ERROR (as documented), also one whose
   * name ends in .glb. */
  small_walker_bake_desc(&d);
  d.source_path = GAIT_C_TEST_TMP;
  EXPECT_BAKE_MESSAGE(GAIT_RESULT_IO_ERROR, &d, "is a folder", NULL);
  tmp_path(dir, sizeof dir, "rows_folder.glb");
  mkdir(dir, 0700);
  d.source_path = dir;
  EXPECT_BAKE_MESSAGE(GAIT_RESULT_IO_ERROR, &d, "is a folder", NULL);

  /* clip_name is refused where there is no choice of clip. */
  small_walker_bake_desc(&d);
  d.clip_name = "Walk";
  EXPECT_BAKE_MESSAGE(GAIT_RESULT_INVALID_ARGUMENT, &d, "the built-in walker has one clip", NULL);
  tmp_path(path, sizeof path, "rows_clip.bvh");
  CHECK(write_file(path, "HIERARCHY\n", 10));
  d.source_path = path;
  EXPECT_BAKE_MESSAGE(GAIT_RESULT_INVALID_ARGUMENT, &d, "is not a glTF file", NULL);

  /* A glTF whose buffer lies outside its folder: UNSUPPORTED, naming the uri
   * and telling nothing of the file (4,321 bytes) it points at. */
  {
    static const char kDoc[] =
        "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}],"
        " \"nodes\": [{\"name\": \"root\"}], \"skins\": [{\"joints\": [0]}],"
        " \"buffers\": [{\"byteLength\": 8, \"uri\": \"../rows_secret.bin\"}]}";
    char secret[4321];
    memset(secret, 'S', sizeof secret);
    tmp_path(path, sizeof path, "rows_secret.bin");
    CHECK(write_file(path, secret, sizeof secret));
    tmp_path(dir, sizeof dir, "rows_model");
    mkdir(dir, 0700);
    tmp_path(path, sizeof path, "rows_model/m.gltf");
    CHECK(write_file(path, kDoc, sizeof kDoc - 1));
    small_walker_bake_desc(&d);
    d.source_path = path;
    EXPECT_BAKE_MESSAGE(GAIT_RESULT_UNSUPPORTED, &d,
                        "buffers[0].uri '../rows_secret.bin' is refused: it has a '..' segment",
                        "4321");
  }

  /* A clip that is not a walk (the CMU walk with a Frame Time of 2 s, a
   * 266 s cycle): UNSUPPORTED, with what was measured. */
  if (have_data("bvh/cmu_02_01_walk.bvh", other, sizeof other)) {
    /* read_file's bytes with a NUL after them, for strstr. */
    unsigned char* raw = read_file(other, &n);
    char* text = raw ? (char*)malloc((size_t)n + 1) : NULL;
    char* at;
    if (text) {
      memcpy(text, raw, (size_t)n);
      text[n] = '\0';
    }
    free(raw);
    at = text ? strstr(text, "Frame Time:") : NULL;
    char* end = at ? strchr(at, '\n') : NULL;
    CHECK(end != NULL);
    if (end) {
      FILE* f;
      tmp_path(path, sizeof path, "rows_slow.bvh");
      f = fopen(path, "wb");
      CHECK(f != NULL);
      if (f) {
        fwrite(text, 1, (size_t)(at - text), f);
        fputs("Frame Time: 2", f);
        fwrite(end, 1, (size_t)(n - (end - text)), f);
        fclose(f);
      }
      small_walker_bake_desc(&d);
      d.source_path = path;
      EXPECT_BAKE_MESSAGE(GAIT_RESULT_UNSUPPORTED, &d, "not a walk: one cycle", NULL);
    }
    free(text);
  }

  /* The controller desc: a start position and heading may be negative;
   * max_substep is 0.001..1 s and max_tick at most 10 s. */
  memset(&cd, 0, sizeof cd);
  cd.asset = g_walker;
  cd.start_position.x = -3.0f;
  cd.start_position.z = -2.0f;
  cd.start_heading = -2.5f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&cd, &c, &e.err));
  if (c) {
    gait_controller_state s = get_state(c);
    CHECK(s.position.x == -3.0f && s.position.z == -2.0f);
    CHECK(fabsf(wrap_angle(s.facing + 2.5f)) < 1e-4f);
    gait_controller_destroy(c);
    c = NULL;
  }
  memset(&cd, 0, sizeof cd);
  cd.asset = g_walker;
  cd.max_substep = 0.0005f;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_create(&cd, &c, &e.err));
  cd.max_substep = 1.5f;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_create(&cd, &c, &e.err));
  cd.max_substep = 1.0f;
  cd.max_tick = 10.5f;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_controller_create(&cd, &c, &e.err));
  cd.max_tick = 10.0f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_controller_create(&cd, &c, &e.err));
  gait_controller_destroy(c);
}

/* ---- main ---------------------------------------------------------------------- */

int main(void) {
  static const named_test tests[] = {
      {"version", test_version},
      {"result_strings", test_result_strings},
      {"error_buffer", test_error_buffer},
      {"bake_walker", test_bake_walker},
      {"bake_errors", test_bake_errors},
      {"save_and_load", test_save_and_load},
      {"mutated_assets", test_mutated_assets},
      {"joints", test_joints},
      {"samples", test_samples},
      {"envelope", test_envelope},
      {"check_motion", test_check_motion},
      {"controller_create_errors", test_controller_create_errors},
      {"null_handles", test_null_handles},
      {"pose_buffers", test_pose_buffers},
      {"bad_ticks", test_bad_ticks},
      {"clamped_tick_is_logged", test_clamped_tick_is_logged},
      {"tick_batch", test_tick_batch},
      {"reset_and_teleport", test_reset_and_teleport},
      {"path_follower_errors", test_path_follower_errors},
      {"update_then_batch_is_step", test_update_then_batch_is_step},
      {"walk_walker", test_walk_walker},
      {"allocator_and_lifetime", test_allocator_and_lifetime},
      {"real_clips", test_real_clips},
      {"header_rows", test_header_rows},
  };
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
  for (i = 0; i < sizeof tests / sizeof tests[0]; ++i) {
    const int before = g_failures;
    printf("[ RUN  ] %s\n", tests[i].name);
    fflush(stdout);
    tests[i].run();
    printf("[ %s ] %s\n", g_failures == before ? " OK " : "FAIL", tests[i].name);
  }
  free(g_samples);
  gait_asset_destroy(g_walker);
  return test_summary("gait_c_api_tests");
}
