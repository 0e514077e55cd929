/* The C API suite (C99), the asset: bake the built-in walker (progress,
 * logging, info), save and load from a file and from memory, every bad
 * file its own code, 300 mutated files refused or usable, joints and the
 * rest pose, and the source frames a bake takes from a real clip. */
/* mkfifo and stat are POSIX: asked for before any header. */
#define _POSIX_C_SOURCE 200809L

#include "gait.h" /* first: the header compiles on its own */

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "c_test_support.h"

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
  CHECK(info.index.min_quality == 0.0f && info.index.neighbours == 16 &&
        info.index.quality_weight == 0.25f && info.index.stride_weight == 1.5f);
  /* Progress: reported, never backwards, finishing at the total: the
   * samples listed here (the forward walk's) and the backward walk's, the
   * same grid again (no refinement was asked). */
  CHECK(prog.calls > 0);
  CHECK(!prog.went_back);
  CHECK(prog.last_done == prog.last_total && prog.last_total == 2 * info.sample_count);
  /* The logger heard what was baked, at INFO, and no error. */
  CHECK(log.count[GAIT_LOG_LEVEL_INFO] >= 1);
  CHECK(log.count[GAIT_LOG_LEVEL_ERROR] == 0);
  CHECK(gait_asset_destroy(a) == GAIT_RESULT_OK);
}

/* ---- save and load ---------------------------------------------------------- */

/* A load that must fail with `expected`, leaving its output alone. */
static void expect_load_failure(gait_result expected, const gait_asset_load_desc* d, const char* what,
                                const char* file, int line) {
  gait_asset* a = (gait_asset*)kSentinel;
  test_error e;
  gait_result r;
  test_error_init(&e);
  r = gait_asset_load(d, &a, &e.err);
  check_failure(expected, r, a == (gait_asset*)kSentinel, e.text, "load", what, file, line);
}
#define EXPECT_LOAD_FAILURE(expected, desc, what) \
  expect_load_failure(expected, desc, what, __FILE__, __LINE__)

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
    /* The default (0) admits every valid sample. */
    d.index.min_quality = 0.0f;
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
    bytes[4] = 1; /* version 1: ungraded quality, refused with a request to rebake */
    EXPECT_LOAD_FAILURE(GAIT_RESULT_UNSUPPORTED, &d, "version 1");
    bytes[4] = 2;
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

  /* The frozen version-2 file of the format tests loads. */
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

/* Any bytes: a documented code, never a crash; a loaded asset is usable.
 * The bytes are those of the walker.gait that test_save_and_load wrote. */
/* gait_asset_save refuses "", a FIFO and a folder, changing nothing; a
 * user's own "<name>.tmp" beside the target is never touched. A load's
 * index options: a non-finite number is INVALID_ARGUMENT (the result's
 * definition), a finite one out of range OUT_OF_RANGE. */
static void test_save_refusals(void) {
  char path[512], other[512];
  gait_asset_load_desc ld;
  gait_asset* a = (gait_asset*)kSentinel;
  struct stat st;
  test_error e;
  long n;
  unsigned char* bytes;
  test_error_init(&e);

  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_save(g_walker, "", &e.err));
  CHECK(strcmp(e.text, "gait_asset_save: path is empty") == 0);
  /* A FIFO (like a device) is refused with IO_ERROR and stays what it was. */
  tmp_path(path, sizeof path, "rows_fifo.gait");
  remove(path);
  CHECK(mkfifo(path, 0600) == 0);
  CHECK_RESULT(GAIT_RESULT_IO_ERROR, gait_asset_save(g_walker, path, &e.err));
  CHECK(stat(path, &st) == 0 && S_ISFIFO(st.st_mode));
  remove(path);
  /* A folder too; the temporary file is a fresh mkstemp name. */
  CHECK_RESULT(GAIT_RESULT_IO_ERROR, gait_asset_save(g_walker, GAIT_C_TEST_TMP, &e.err));
  tmp_path(path, sizeof path, "rows_keep.gait");
  tmp_path(other, sizeof other, "rows_keep.gait.tmp");
  CHECK(write_file(other, "mine", 4));
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_save(g_walker, path, &e.err));
  bytes = read_file(other, &n);
  CHECK(bytes && n == 4 && memcmp(bytes, "mine", 4) == 0);
  free(bytes);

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
}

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

/* ---- source frames of a real clip --------------------------------------------- */

/* first_frame/last_frame choose the source frames; a caller of the older
 * header (struct_size without them) gets the whole clip. */
static void test_frame_range(void) {
  char path[1024];
  gait_asset_bake_desc d;
  gait_asset* whole = NULL;
  gait_asset* part = NULL;
  gait_asset* old = NULL;
  gait_asset_info wi, pi, oi;
  test_error e;
  test_error_init(&e);
  if (!have_data("bvh/cmu_02_01_walk.bvh", path, sizeof path)) return;
  small_walker_bake_desc(&d);
  d.source_path = path;
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_bake(&d, &whole, &e.err));
  /* The first 141 frames hold one cycle (frames 0..131), not the whole
   * clip's best (frames 186..319): another cycle length. */
  d.first_frame = 0;
  d.last_frame = 140;
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_bake(&d, &part, &e.err));
  small_walker_bake_desc(&d);
  d.source_path = path;
  d.first_frame = 999; /* must not be read */
  d.last_frame = 1000;
  d.struct_size = (uint32_t)offsetof(gait_asset_bake_desc, first_frame);
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_bake(&d, &old, &e.err));
  if (whole && part && old) {
    memset(&wi, 0, sizeof wi);
    memset(&pi, 0, sizeof pi);
    memset(&oi, 0, sizeof oi);
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(whole, &wi, NULL));
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(part, &pi, NULL));
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_get_info(old, &oi, NULL));
    printf("  cmu_02_01 whole clip: cycle %.4f m in %.4f s; frames 0..140: %.4f m in %.4f s\n",
           (double)wi.cycle_length, (double)wi.cycle_duration, (double)pi.cycle_length,
           (double)pi.cycle_duration);
    CHECK(fabsf(wi.cycle_length - pi.cycle_length) > 1e-3f);
    CHECK(oi.cycle_length == wi.cycle_length && oi.frame_count == wi.frame_count);
  }
  gait_asset_destroy(whole);
  gait_asset_destroy(part);
  gait_asset_destroy(old);
  small_walker_bake_desc(&d);
  d.source_path = path;
  d.first_frame = -1;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "negative first_frame");
  d.first_frame = 50;
  d.last_frame = 40;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "last_frame before first_frame");
  d.first_frame = 100000;
  d.last_frame = 0;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_OUT_OF_RANGE, &d, "first_frame past the clip");
  d.struct_size = (uint32_t)offsetof(gait_asset_bake_desc, first_frame) + 4;
  EXPECT_BAKE_FAILURE(GAIT_RESULT_INVALID_ARGUMENT, &d, "a struct_size of neither header");
}

int main(void) {
  static const named_test tests[] = {
      {"bake_walker", test_bake_walker},
      {"save_and_load", test_save_and_load},
      {"save_refusals", test_save_refusals},
      {"mutated_assets", test_mutated_assets},
      {"joints", test_joints},
      {"frame_range", test_frame_range},
  };
  return run_walker_suite("gait_c_api_asset_tests", tests, sizeof tests / sizeof tests[0]);
}
