/* The C API suite (C99), versions and errors: the version macros and call,
 * every result's string, the message buffer (truncation, UTF-8, clearing),
 * every bad bake desc and source file with its documented code, and NULL
 * handles and bad struct sizes everywhere. */
/* mkdir is POSIX: asked for before any header. */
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

/* ---- bake errors ---------------------------------------------------------- */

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

/* The sources gait_asset_bake refuses, each with the code gait.h gives it
 * and a message that says why. */
static void test_bake_source_refusals(void) {
  char path[512], other[512], dir[512];
  gait_asset_bake_desc d;
  long n;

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
    char* end;
    if (text) {
      memcpy(text, raw, (size_t)n);
      text[n] = '\0';
    }
    free(raw);
    at = text ? strstr(text, "Frame Time:") : NULL;
    end = at ? strchr(at, '\n') : NULL;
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
}

/* ---- NULL handles ----------------------------------------------------------- */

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

int main(void) {
  static const named_test tests[] = {
      {"version", test_version},
      {"result_strings", test_result_strings},
      {"error_buffer", test_error_buffer},
      {"bake_errors", test_bake_errors},
      {"bake_source_refusals", test_bake_source_refusals},
      {"null_handles", test_null_handles},
  };
  return run_walker_suite("gait_c_api_errors_tests", tests, sizeof tests / sizeof tests[0]);
}
