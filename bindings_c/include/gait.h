/*
 * gait.h — the C API of Gait, a steerable, foot-locked locomotion controller
 * built from one walk cycle.
 *
 * C99; compiles as C and as C++. Link libgait_c.so (exports only gait_
 * symbols) or the static libgait_c.a (which also needs -lflann_cpp
 * -ltinygltf -lstdc++ -lm -lpthread). Guide: docs/c-api.md.
 *
 * Conventions (the same as the C++ SDK): metres, seconds, radians; Y up,
 * right-handed; the ground is y = 0 and a point on it is (x, z); a yaw turns
 * about +Y and a yaw of 0 faces +Z. Quaternions are (x, y, z, w).
 *
 * Objects. Three opaque handles, each made by a create call and released by
 * its destroy call:
 *   gait_asset          an immutable baked motion (the analysed walk cycle,
 *                       its quality samples and the search index over them);
 *                       made by gait_asset_load() or gait_asset_bake().
 *   gait_controller     one walking character, made from an asset.
 *   gait_path_follower  turns waypoints or a target into the velocity and
 *                       heading a controller is ticked with.
 *
 * Descriptions. Every create call takes a `*_desc` struct whose first field
 * is `struct_size`: 0 or sizeof(the struct). A zero-initialized desc means
 * "all defaults" (each field says what its zero means). Output structs that
 * may grow (gait_asset_info, gait_controller_state) have the same field and
 * the same rule. A struct that grew by fields appended at its end (noted at
 * the field) also takes the sizes it had before.
 *
 * Results. Every call returns a gait_result (except gait_get_version() and
 * gait_result_string()). The last parameter `err` of most calls is an
 * optional gait_error: a caller-owned buffer that receives the detailed
 * message (file, field, value). There is no global "last error". A failing
 * call changes nothing: outputs are written only on GAIT_RESULT_OK, with
 * three documented exceptions: GAIT_RESULT_BUFFER_TOO_SMALL writes the
 * needed count, an envelope query's GAIT_RESULT_NOT_FOUND writes an empty
 * range, and gait_controller_tick_batch() still ticks the valid entries.
 *
 * Ownership. The caller owns every buffer it passes in; Gait never keeps a
 * pointer to one after a call returns. Pointers Gait returns (joint names,
 * gait_controller_get_asset) stay valid while the asset lives.
 *
 * Threads. An asset is immutable: any number of threads may call the
 * gait_asset_* queries and create and tick controllers of one asset at the
 * same time. A controller or a path follower is used by one thread at a time
 * (different ones on different threads at once is fine). Callbacks
 * (allocator, logger) run on the thread of the call that triggered them, so
 * when an asset's controllers run on several threads they must be
 * thread-safe.
 */
#ifndef GAIT_H_
#define GAIT_H_

#include <stddef.h>
#include <stdint.h>

/* ---- version ------------------------------------------------------------ */

#define GAIT_VERSION_MAJOR 0
#define GAIT_VERSION_MINOR 5
#define GAIT_VERSION_PATCH 0
#define GAIT_MAKE_VERSION(major, minor, patch) \
  ((((uint32_t)(major)) << 16) | (((uint32_t)(minor)) << 8) | ((uint32_t)(patch)))
#define GAIT_VERSION GAIT_MAKE_VERSION(GAIT_VERSION_MAJOR, GAIT_VERSION_MINOR, GAIT_VERSION_PATCH)
#define GAIT_VERSION_STRING "0.5.0"

/* ---- export macro ------------------------------------------------------- */

#if defined(_WIN32)
#if defined(GAIT_C_BUILDING_SHARED)
#define GAIT_API __declspec(dllexport)
#elif defined(GAIT_C_SHARED)
#define GAIT_API __declspec(dllimport)
#else
#define GAIT_API
#endif
#elif defined(__GNUC__) || defined(__clang__)
#define GAIT_API __attribute__((visibility("default")))
#else
#define GAIT_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- results and errors ------------------------------------------------- */

typedef enum gait_result {
  GAIT_RESULT_OK = 0,
  GAIT_RESULT_INVALID_ARGUMENT = 1, /* NULL handle or pointer, bad struct_size, non-finite number */
  GAIT_RESULT_NOT_FOUND = 2,        /* no such file, joint or clip; no sample qualifies */
  GAIT_RESULT_PARSE_ERROR = 3,      /* malformed glTF/BVH (the message says where) */
  GAIT_RESULT_UNSUPPORTED = 4,      /* unknown file type, newer or older (version 1) asset
                                       format version, a clip
                                       that is not a walk, an IK rig, a glTF uri outside
                                       the glTF's folder */
  GAIT_RESULT_IO_ERROR = 5,         /* the OS refused a read or write; a folder or device
                                       where a file belongs */
  GAIT_RESULT_CORRUPT = 6,          /* a .gait file failed its tag, size, hash or content checks */
  GAIT_RESULT_OUT_OF_RANGE = 7,     /* a number outside its documented limits */
  GAIT_RESULT_BUFFER_TOO_SMALL = 8, /* capacity < needed; the needed count was written */
  GAIT_RESULT_OUT_OF_MEMORY = 9,    /* an allocation failed */
  GAIT_RESULT_INTERNAL = 10,        /* a bug in Gait; please report it */
  GAIT_RESULT_FORCE_32 = 0x7fffffff
} gait_result;

/* A static, NUL-terminated name such as "GAIT_RESULT_NOT_FOUND" followed by a
 * short description; "unknown gait_result" for a value not listed above. */
GAIT_API const char* gait_result_string(gait_result result);

/* Packed GAIT_MAKE_VERSION(major, minor, patch) of the library; compare it
 * with GAIT_VERSION to catch a header/library mismatch. */
GAIT_API uint32_t gait_get_version(void);

/* Optional detail of a failure, in a caller-owned buffer.
 *   message           where the text goes (may be NULL: only `result` and
 *                     `message_length` are written);
 *   message_capacity  bytes at `message`; the text is truncated to fit (at a
 *                     UTF-8 character boundary) and always NUL-terminated
 *                     when the capacity is > 0;
 *   message_length    out: the full length of the message in bytes, without
 *                     the NUL (like snprintf), even when it was truncated;
 *   result            out: the code the call returned.
 * On success `result` is GAIT_RESULT_OK and the message is "". */
typedef struct gait_error {
  char* message;
  size_t message_capacity;
  size_t message_length;
  gait_result result;
} gait_error;

/* ---- callbacks: allocation and logging ---------------------------------- */

/* Allocation hooks, given per asset, controller or path follower (never
 * process-wide). Both NULL = malloc/free; exactly one NULL is
 * GAIT_RESULT_INVALID_ARGUMENT. `alloc` returns memory aligned for any type
 * (as malloc does) or NULL (the call then fails with
 * GAIT_RESULT_OUT_OF_MEMORY); `free` never receives NULL.
 * What goes through them: everything a controller, a path follower and
 * their clones hold (the handle, the C++ controller and its pose arrays,
 * the path), and an asset's handle. What does not: the asset's baked data
 * and search index (loaded or baked by the C++ SDK with operator new;
 * gait_asset_get_memory_size() counts them), and short-lived buffers within
 * one call (error messages). Ticks, saves, loads of state and queries
 * allocate nothing through the hooks; see docs/c-api.md, "Memory", for the
 * index search's one FLANN vector and the threads of
 * gait_controller_tick_batch_parallel(). `user_data` must stay valid until
 * the object (and, for an asset, every controller made from it) is
 * destroyed. */
typedef struct gait_allocator {
  void* (*alloc)(size_t size, void* user_data);
  void (*free)(void* ptr, void* user_data);
  void* user_data;
} gait_allocator;

typedef enum gait_log_level {
  GAIT_LOG_LEVEL_ERROR = 0,   /* a call failed (the message is the gait_error text) */
  GAIT_LOG_LEVEL_WARNING = 1, /* e.g. a tick's dt was clamped to max_tick */
  GAIT_LOG_LEVEL_INFO = 2,    /* e.g. what a bake or load produced */
  GAIT_LOG_LEVEL_FORCE_32 = 0x7fffffff
} gait_log_level;

/* Log hook, per object. NULL func = no logging. Failures of calls on an
 * object are logged at ERROR, except GAIT_RESULT_BUFFER_TOO_SMALL and the
 * GAIT_RESULT_NOT_FOUND answers of the envelope queries, which are answers
 * rather than errors. `message` is valid only during the call. */
typedef struct gait_logger {
  void (*func)(gait_log_level level, const char* message, void* user_data);
  void* user_data;
} gait_logger;

/* ---- plain value types (fixed layout; no struct_size) ------------------- */

/* A point or vector on the ground plane: world x and z (m, or m/s). */
typedef struct gait_vec2 {
  float x;
  float z;
} gait_vec2;

/* Translation (m), rotation quaternion (x, y, z, w), scale; applied T*R*S. */
typedef struct gait_transform {
  float translation[3];
  float rotation[4];
  float scale[3];
} gait_transform;

/* A 4x4 matrix, column-major (m[12..14] is the translation), as OpenGL and
 * glTF store them. */
typedef struct gait_mat4 {
  float m[16];
} gait_mat4;

/* The deformation parameters p of the cycle (docs/concepts.md, "The deformations"). */
typedef struct gait_params {
  float turn;    /* path rotation per cycle (rad); + turns left (about +Y) */
  float stride;  /* scale of the root displacement (>= 0) */
  float facing;  /* body yaw offset from the path (rad) */
  float cadence; /* playback rate; speed = stride * cadence * neutral speed */
} gait_params;

/* One axis of the parameter box. count 0 = this axis's default (see
 * gait_param_box); otherwise 1..100000 grid points from min to max
 * (min <= max, finite; a single point samples min). */
typedef struct gait_param_axis {
  float min;
  float max;
  int32_t count;
} gait_param_axis;

/* The box of parameters a bake samples on a grid. Defaults per axis:
 * turn [-pi, pi] rad x 25, stride [0, 1.5] x 16, facing [-pi, pi] rad x 19,
 * cadence [0.6, 1.6] x 6. refine_levels: bisection passes near the valid
 * boundary; 0 = the default (1), negative = none, at most 8. */
typedef struct gait_param_box {
  gait_param_axis turn;
  gait_param_axis stride;
  gait_param_axis facing;
  gait_param_axis cadence;
  int32_t refine_levels;
} gait_param_box;

/* Options of the search index over the asset's samples. Zero = default. A
 * non-finite value is INVALID_ARGUMENT; a finite one outside its limits is
 * OUT_OF_RANGE. */
typedef struct gait_index_options {
  /* The paper's controllable quality: samples below it are never used, nor
   * are discarded ones. (0, 1]; 0 = the default: every valid sample. A
   * sample's quality is the lowest of its graded terms (gait_sample), 1 at
   * the source cycle and 0 at a failure edge: 0.5 keeps the samples up to
   * 87 % of the way to every edge, 0.9 up to 63 % (docs/quality-space.md). */
  float min_quality;
  /* Nearest samples considered per query, 1..64; 0 = the default 16. */
  int32_t neighbours;
  /* Among them the lowest distance + quality_weight * e / (e + max IK
   * error) + stride_weight * |stride - 1| wins, e the sample's IK error
   * (the share is 0 where its IK reaches every goal).
   * 0 = the default 0.25; a negative value means exactly 0. */
  float quality_weight;
  /* Preference for the source's own stride (speed from cadence rather than
   * from stretched steps, whose gap the feet must close at toe-off).
   * 0 = the default 1.5; a negative value means exactly 0. */
  float stride_weight;
} gait_index_options;

typedef enum gait_side {
  GAIT_SIDE_LEFT = 0,
  GAIT_SIDE_RIGHT = 1,
  GAIT_SIDE_FORCE_32 = 0x7fffffff
} gait_side;

/* Joint indices of the hips and, per side (gait_side), the leg chain.
 * toe is -1 when the skeleton has no toe joint. */
typedef struct gait_leg_map {
  int32_t hips;
  int32_t upper[2];
  int32_t lower[2];
  int32_t foot[2];
  int32_t toe[2];
} gait_leg_map;

/* ---- asset -------------------------------------------------------------- */

typedef struct gait_asset gait_asset;

/* Load a baked .gait file (written by gait_asset_save() or `gait bake`). */
typedef struct gait_asset_load_desc {
  uint32_t struct_size; /* 0 or sizeof(gait_asset_load_desc) */
  /* The file, UTF-8. Ignored when `data` is set. */
  const char* path;
  /* Or the whole file in memory (header and payload): `size` bytes at
   * `data`, copied during the call. */
  const void* data;
  size_t size;
  gait_index_options index;
  gait_allocator allocator;
  gait_logger logger;
} gait_asset_load_desc;

typedef enum gait_up_axis {
  GAIT_UP_AXIS_AUTO = 0, /* BVH: detected from the rest skeleton */
  GAIT_UP_AXIS_Y = 1,
  GAIT_UP_AXIS_Z = 2,
  GAIT_UP_AXIS_FORCE_32 = 0x7fffffff
} gait_up_axis;

/* Called during a bake with the samples done so far and the current total
 * (the total grows when refinement starts). Never called concurrently. */
typedef void (*gait_progress_func)(int32_t done, int32_t total, void* user_data);

/* Import a walk clip, analyse its cycle and bake the quality space. */
typedef struct gait_asset_bake_desc {
  uint32_t struct_size; /* 0 or sizeof(gait_asset_bake_desc) */
  /* A .gltf/.glb or .bvh file (UTF-8); NULL or "" = the built-in walker. */
  const char* source_path;
  /* glTF animation name; NULL or "" = the one named Walking or Walk, else the
   * first. Only for a .gltf/.glb source: INVALID_ARGUMENT for a BVH or the
   * built-in walker, which have one clip. */
  const char* clip_name;
  /* BVH metres per file unit; 0 = detected from the leg length. Used for a
   * BVH source only (glTF is in metres; the walker is built in metres). */
  float bvh_scale;
  gait_up_axis bvh_up; /* BVH only, like bvh_scale */
  /* Leg joints when the names are not detected, in the form
   * "hips=H,left=UPPER:LOWER:FOOT[:TOE],right=UPPER:LOWER:FOOT[:TOE]" (any
   * part may be left out); NULL or "" = detect. */
  const char* legs;
  gait_param_box box;
  /* Worker threads of the bake; 0 = every hardware thread; at most 4 x the
   * hardware threads. */
  int32_t threads;
  gait_progress_func progress; /* optional */
  void* progress_user_data;
  gait_index_options index;
  gait_allocator allocator;
  gait_logger logger;
  /* Source frames to take the cycle from, inclusive, numbered as the
   * analysis numbers them (a BVH file's reference T-pose frame 0, when it has
   * one, is not counted). last_frame <= 0 = to the clip's end, so a zero
   * desc takes the whole clip. Within the range a take
   * longer than a few cycles gives its cycle from its steady walking part.
   * These two fields were appended to the struct: a caller built against a
   * gait.h without them passes that shorter struct_size (0 still means
   * this header's) and gets the whole clip. */
  int32_t first_frame;
  int32_t last_frame;
} gait_asset_bake_desc;

/* Loads a .gait file and builds the search index over the samples that are
 * valid and have quality >= index.min_quality.
 * Errors: INVALID_ARGUMENT (NULL desc/out, bad struct_size, neither path nor
 * data, one allocator hook NULL); NOT_FOUND (no such file, or no sample
 * qualifies); IO_ERROR; CORRUPT (bad tag, size, hash or content; the message
 * gives the byte offset and field); UNSUPPORTED (a newer format version, or
 * version 1, whose ungraded quality must be rebaked);
 * OUT_OF_RANGE (a finite index option outside its limits; a non-finite one
 * is INVALID_ARGUMENT); OUT_OF_MEMORY. *out is set only on OK. */
GAIT_API gait_result gait_asset_load(const gait_asset_load_desc* desc, gait_asset** out,
                                     gait_error* err);

/* Imports desc->source_path (or the built-in walker), detects the legs,
 * analyses the cycle, bakes the box on desc->threads threads and builds the
 * index. Seconds: the default box has 45600 grid samples; a 9x9x5x3 box
 * takes well under a second on two cores. A glTF's external buffers and
 * images are read from its own folder (and below) only. Errors: as
 * gait_asset_load(), plus NOT_FOUND (missing file or clip, unmappable legs,
 * no sample valid), PARSE_ERROR (a malformed glTF/BVH file or legs spec),
 * UNSUPPORTED (file type; a clip that is not a walk, e.g. a cycle longer
 * than 5 s; an IK rig whose feet are not under the legs; a glTF uri that is
 * absolute, has '..' or leads outside the glTF's folder), IO_ERROR (the
 * source is a folder or cannot be read), INVALID_ARGUMENT (a box axis,
 * cadence.min <= 0, threads < 0, bvh_scale < 0, an unknown bvh_up,
 * clip_name with a source that is not glTF, first_frame < 0, a
 * last_frame > 0 before first_frame, a non-finite index option),
 * OUT_OF_RANGE (refine_levels > 8, threads > 4 x the hardware threads, a
 * value out of range in a BVH file, a finite index option out of range, a
 * frame range outside the clip). */
GAIT_API gait_result gait_asset_bake(const gait_asset_bake_desc* desc, gait_asset** out,
                                     gait_error* err);

/* Releases the caller's reference. Controllers made from the asset keep it
 * alive until they are destroyed; the handle itself must not be used after
 * this call. NULL is a no-op. Always GAIT_RESULT_OK. */
GAIT_API gait_result gait_asset_destroy(gait_asset* asset);

/* Writes the asset as a .gait file: into a fresh temporary file beside
 * `path` (mkstemp), renamed onto it only when complete; a symbolic link is
 * written through to its file. Errors: INVALID_ARGUMENT (NULL, ""), IO_ERROR
 * (`path` is a folder, device, FIFO or socket, its folder is missing, or the
 * OS refuses the write; nothing existing is changed). */
GAIT_API gait_result gait_asset_save(const gait_asset* asset, const char* path, gait_error* err);

typedef struct gait_asset_info {
  uint32_t struct_size; /* in: 0 or sizeof(gait_asset_info) */
  int32_t joint_count;
  int32_t frame_count;       /* frames in the cycle */
  float fps;                 /* frames per second of the cycle */
  float cycle_duration;      /* s at cadence 1 */
  float cycle_length;        /* m walked by one neutral cycle */
  float neutral_speed;       /* m/s of the neutral cycle (stride 1, cadence 1) */
  /* The counts are of the forward walk; an asset baked by this version also
   * holds a backward walk (the same box on the cycle played in reverse),
   * which controllers turn round to when asked to move away from where they
   * face, and which a bake's progress counts too. */
  int32_t sample_count;      /* quality samples baked */
  int32_t valid_sample_count;
  int32_t indexed_sample_count; /* valid and quality >= min_quality */
  gait_index_options index;  /* the options in effect (defaults filled in) */
  gait_param_box box;        /* the box the asset was baked with */
  gait_leg_map legs;
  /* The tolerances of the envelope queries (see below), derived from the
   * box's grid spacing at its fastest cadence. */
  float turn_rate_tolerance; /* rad/s */
  float speed_tolerance;     /* m/s */
  float facing_tolerance;    /* rad */
  float motion_tolerance;    /* normalized key units (gait_asset_check_motion) */
} gait_asset_info;

/* Errors: INVALID_ARGUMENT (NULL, bad out->struct_size). */
GAIT_API gait_result gait_asset_get_info(const gait_asset* asset, gait_asset_info* out,
                                         gait_error* err);

/* *out_name = the joint's NUL-terminated UTF-8 name, owned by the asset.
 * Errors: INVALID_ARGUMENT (NULL), OUT_OF_RANGE (joint outside
 * [0, joint_count)). */
GAIT_API gait_result gait_asset_get_joint_name(const gait_asset* asset, int32_t joint,
                                               const char** out_name, gait_error* err);

/* *out_joint = the index of the joint with exactly this name.
 * Errors: INVALID_ARGUMENT (NULL), NOT_FOUND. */
GAIT_API gait_result gait_asset_find_joint(const gait_asset* asset, const char* name,
                                           int32_t* out_joint, gait_error* err);

/* Each joint's parent (-1 for a root; parents come before their children).
 * Writes joint_count entries to `parents` and *out_count = joint_count.
 * `parents` may be NULL when capacity is 0.
 * Errors: INVALID_ARGUMENT (NULL asset or out_count, NULL parents with a
 * capacity > 0, negative capacity), BUFFER_TOO_SMALL (capacity < joint_count:
 * only *out_count is written). The same rule holds for every
 * (buffer, capacity, out_count) call below. */
GAIT_API gait_result gait_asset_get_joint_parents(const gait_asset* asset, int32_t* parents,
                                                  int32_t capacity, int32_t* out_count,
                                                  gait_error* err);

/* The rest (bind) pose: each joint's transform relative to its parent. */
GAIT_API gait_result gait_asset_get_rest_pose(const gait_asset* asset, gait_transform* out,
                                              int32_t capacity, int32_t* out_count,
                                              gait_error* err);

/* What a deformation does to the character. */
typedef struct gait_outcome {
  float speed_along;   /* m/s along the body's facing */
  float speed_across;  /* m/s to the body's left */
  float turn_rate;     /* rad/s of the path; + = left */
  float facing_offset; /* rad, body yaw relative to the path */
} gait_outcome;

typedef enum gait_discard_reason {
  GAIT_DISCARD_NONE = 0,       /* valid */
  GAIT_DISCARD_IK = 1,         /* feet out of reach or drifting */
  GAIT_DISCARD_CONTINUITY = 2, /* a leg joint jumps */
  GAIT_DISCARD_COLLISION = 3,  /* the legs interpenetrate */
  GAIT_DISCARD_FORCE_32 = 0x7fffffff
} gait_discard_reason;

/* The graded terms of a sample (docs/quality-space.md), each in [0, 1]: 1
 * where the repaired motion is as good as the source cycle's own, 0 at the
 * edge where the sample fails (the term of its discard reason is 0). */
typedef struct gait_quality_terms {
  float reach;      /* IK margin, IK error and planted drift */
  float continuity; /* the largest per-frame joint jump */
  float clearance;  /* the smallest distance between the leg capsules */
  float timing;     /* leg segment and swing foot speeds (what cadence changes) */
} gait_quality_terms;

/* One baked quality sample: a point of the parameter box and its verdict. */
typedef struct gait_sample {
  gait_params params;
  gait_outcome outcome;
  float quality;              /* [0, 1]: the lowest term; 0 when discarded */
  gait_discard_reason reason; /* GAIT_DISCARD_NONE = valid */
  int32_t indexed;            /* 1 = valid and quality >= min_quality: controllers use it */
  gait_quality_terms terms;   /* what the quality is the lowest of */
} gait_sample;

/* Every sample of the asset (grid first, cadence fastest, then the
 * refinement samples), e.g. to draw the valid region. Buffer rule: see
 * gait_asset_get_joint_parents. */
GAIT_API gait_result gait_asset_get_samples(const gait_asset* asset, gait_sample* out,
                                            int32_t capacity, int32_t* out_count,
                                            gait_error* err);

/* ---- the valid envelope: what the character can really walk ------------- */
/* Answers come from the asset's samples that are valid with quality >=
 * min_quality (the ones controllers use), walking with the body facing the
 * path ("facing ~0": |facing offset| <= facing_tolerance). A sample's speed
 * is its ground speed (m/s) and its turn rate the path's (rad/s; + = left).
 * The tolerances (gait_asset_info) are half a grid step at the box's fastest
 * cadence, so every value between grid samples has a sample in reach:
 *   turn_rate_tolerance = 0.5 * turn step * cadence.max / cycle_duration
 *   speed_tolerance     = 0.5 * stride step * cadence.max * neutral_speed
 *   facing_tolerance    = min(0.5 * facing step, 0.25 rad)
 * (each at least 1e-3). The queries are const and thread-safe. */

typedef struct gait_range {
  float min;
  float max;
  int32_t sample_count; /* samples the range was taken from (> 0 on OK) */
} gait_range;

/* The speeds (m/s) the character walks at, turning at `turn_rate` (rad/s):
 * min and max ground speed of the samples whose turn rate is within
 * turn_rate_tolerance of it. Errors: INVALID_ARGUMENT (NULL, non-finite
 * turn_rate), NOT_FOUND (no such sample: it cannot turn that fast; *out is
 * then {0, 0, 0}). */
GAIT_API gait_result gait_asset_speed_range(const gait_asset* asset, float turn_rate,
                                            gait_range* out, gait_error* err);

/* The turn rates (rad/s; min = fastest right turn, max = fastest left turn)
 * possible at ground speed `speed` (m/s, within speed_tolerance).
 * Errors: INVALID_ARGUMENT (NULL, non-finite or negative speed), NOT_FOUND
 * (no sample at that speed; *out is then {0, 0, 0}). */
GAIT_API gait_result gait_asset_turn_rate_range(const gait_asset* asset, float speed,
                                                gait_range* out, gait_error* err);

/* A motion to ask about: travel at `speed` (m/s, >= 0) along a path turning
 * at `turn_rate` (rad/s), with the body yawed `facing_offset` (rad) from the
 * direction of travel (0 = walking forward, pi/2 = the path goes to the
 * body's right, i.e. strafing right). */
typedef struct gait_motion {
  float speed;
  float turn_rate;
  float facing_offset;
} gait_motion;

typedef struct gait_motion_check {
  int32_t valid;        /* 1 when distance <= motion_tolerance */
  float distance;       /* normalized distance to the nearest qualifying sample */
  float quality;        /* that sample's quality */
  gait_motion nearest;  /* that sample's motion: the closest walkable one */
  int32_t sample;       /* its index among the asset's samples */
} gait_motion_check;

/* Whether the character can walk `motion`: the nearest qualifying sample in
 * the index's normalized outcome space (0.25 m/s, 0.5 rad/s and 0.35 rad
 * count as one unit each; speed is split into along/across the body; facing
 * is compared as an angle) lies within motion_tolerance = half the diagonal
 * of one grid cell in those units. Errors: INVALID_ARGUMENT (NULL,
 * non-finite values, negative speed). */
GAIT_API gait_result gait_asset_check_motion(const gait_asset* asset, const gait_motion* motion,
                                             gait_motion_check* out, gait_error* err);

/* ---- controller --------------------------------------------------------- */

typedef struct gait_controller gait_controller;

typedef enum gait_controller_mode {
  GAIT_CONTROLLER_MODE_GAIT = 0,        /* nearest valid deformation + foot locking + IK */
  GAIT_CONTROLLER_MODE_BASELINE_B0 = 1, /* playback-rate speed + yaw steering, no foot repair */
  GAIT_CONTROLLER_MODE_BASELINE_B1 = 2, /* the deformations without foot locking */
  GAIT_CONTROLLER_MODE_FORCE_32 = 0x7fffffff
} gait_controller_mode;

/* Which root a controller reports (gait_controller_get_root,
 * gait_controller_get_root_delta); the pose in the world is the same. */
typedef enum gait_root_motion {
  /* On the ground under the hips, yawed with them: sways 2-4 cm sideways
   * and a few degrees with every step. */
  GAIT_ROOT_MOTION_PELVIS = 0,
  /* Along the path the steps make, without the sway: for an engine that
   * moves its character capsule by the root delta. */
  GAIT_ROOT_MOTION_PATH = 1,
  GAIT_ROOT_MOTION_FORCE_32 = 0x7fffffff
} gait_root_motion;

/* Every setting float: 0 = the default given; otherwise finite and > 0
 * (max_speed >= 0). start_position and start_heading are any finite values
 * (0 is the origin facing +Z). */
typedef struct gait_controller_desc {
  uint32_t struct_size;     /* 0 or sizeof(gait_controller_desc) */
  const gait_asset* asset;  /* required; the controller keeps it alive */
  gait_controller_mode mode;
  float max_speed;          /* cap on the desired speed (m/s); 0 = none */
  float turn_gain;          /* desired turn rate = gain * heading error (1/s;
                             * half of it within 10 degrees of the way); 5 */
  float max_turn_rate;      /* rad/s; 3.2 */
  float smoothing_time;     /* s the parameters take to approach their target; 0.12 */
  float stand_speed;        /* below this desired speed (m/s) it stops; 0.05 */
  float max_substep;        /* longer ticks are split (s, 0.001..1); 1/60 */
  float max_tick;           /* longer ticks are clamped (s, logged; at most 10); 0.5 */
  float requery_interval;   /* s between index queries at a steady command; 0.1 */
  /* Rate limits: stride per s (3), turn rad per cycle per s (8), facing rad
   * per s (4), cadence per s (1.5). */
  float stride_rate;
  float turn_rate;
  float facing_rate;
  float cadence_rate;
  /* Where it stands at creation and after gait_controller_reset(). */
  gait_vec2 start_position;
  float start_heading;      /* rad */
  /* Zero = the asset's allocator and logger. */
  gait_allocator allocator;
  gait_logger logger;
  /* The root the controller reports and poses the body relative to
   * (gait_root_motion). Appended in 0.2: a caller built against an older
   * gait.h passes its shorter struct_size and gets GAIT_ROOT_MOTION_PELVIS. */
  int32_t root_motion;
} gait_controller_desc;

/* Errors: INVALID_ARGUMENT (NULL desc/out/asset, bad struct_size, a
 * negative or non-finite setting, max_substep outside 0.001..1 s, max_tick
 * above 10 s, a non-finite start, a root_motion that is not a
 * gait_root_motion), OUT_OF_MEMORY. */
GAIT_API gait_result gait_controller_create(const gait_controller_desc* desc,
                                            gait_controller** out, gait_error* err);

/* NULL is a no-op. Always GAIT_RESULT_OK. */
GAIT_API gait_result gait_controller_destroy(gait_controller* controller);

/* One tick's command. */
typedef struct gait_tick_input {
  float dt;           /* s, finite, >= 0 (0 refreshes the pose only) */
  gait_vec2 velocity; /* desired world velocity (m/s); below stand_speed = stop */
  float heading;      /* desired facing yaw (rad; any finite angle) */
} gait_tick_input;

/* Advances the character by input->dt toward the desired velocity and
 * heading. Does not allocate through the hooks. (The index search it makes
 * when the command changed, or every requery_interval, allocates 16 bytes
 * once or twice inside FLANN: see gait/runtime/param_index.h.)
 * Errors: INVALID_ARGUMENT (NULL, or a non-finite or negative value: the
 * controller is left exactly as it was, so the next valid tick works).
 * A dt longer than max_tick is clamped (OK, logged as a warning, and
 * reported by gait_controller_state.last_tick_clamped). */
GAIT_API gait_result gait_controller_tick(gait_controller* controller,
                                          const gait_tick_input* input, gait_error* err);

/* Ticks controllers[i] with inputs[i] for i in [0, count), in order, on the
 * calling thread (split the array across your own workers to use several
 * threads; controllers must then be distinct between workers). Each entry
 * is independent: a failing entry leaves its controller unchanged and the
 * others are still ticked. `results` (optional, count entries) receives each
 * entry's code. Returns OK when every entry succeeded, else the first
 * failing entry's code (err names the entry). count 0 is OK.
 * Errors: INVALID_ARGUMENT (NULL arrays with count > 0, a NULL controller,
 * a bad input). */
GAIT_API gait_result gait_controller_tick_batch(gait_controller* const* controllers,
                                                const gait_tick_input* inputs, size_t count,
                                                gait_result* results, gait_error* err);

/* The pose after the last tick, joint_count entries:
 * local:  each joint relative to its parent; root joints relative to the
 *         root transform (gait_controller_get_root);
 * model:  each joint relative to the root transform (column-major 4x4).
 * World = root * model. Errors: see gait_asset_get_joint_parents. */
GAIT_API gait_result gait_controller_get_local_pose(const gait_controller* controller,
                                                    gait_transform* out, int32_t capacity,
                                                    int32_t* out_count, gait_error* err);
GAIT_API gait_result gait_controller_get_model_pose(const gait_controller* controller,
                                                    gait_mat4* out, int32_t capacity,
                                                    int32_t* out_count, gait_error* err);

/* The character's root in the world: on the ground under the hips, yawed to
 * the body's facing. Errors: INVALID_ARGUMENT (NULL). */
GAIT_API gait_result gait_controller_get_root(const gait_controller* controller,
                                              gait_transform* out, gait_error* err);

typedef enum gait_foot_phase {
  GAIT_FOOT_PHASE_FLYING = 0,     /* swing: follows the animation */
  GAIT_FOOT_PHASE_LANDING = 1,    /* settling onto its lock */
  GAIT_FOOT_PHASE_SUPPORTING = 2, /* planted */
  GAIT_FOOT_PHASE_DEPARTING = 3,  /* heel rising, leaving the lock */
  GAIT_FOOT_PHASE_FORCE_32 = 0x7fffffff
} gait_foot_phase;

/* Which part of a foot touches the ground. */
typedef enum gait_foot_contact {
  GAIT_FOOT_CONTACT_NONE = 0, /* Flying: in the air */
  GAIT_FOOT_CONTACT_HEEL = 1, /* Landing: the heel has struck; settling onto the lock */
  GAIT_FOOT_CONTACT_FOOT = 2, /* Supporting: the whole foot, pinned at the ankle's lock */
  GAIT_FOOT_CONTACT_TOE = 3,  /* Departing: the heel rises, the foot pivots on its toe */
  GAIT_FOOT_CONTACT_FORCE_32 = 0x7fffffff
} gait_foot_contact;

typedef struct gait_foot_state {
  gait_foot_phase phase;
  /* 1 = pinned to the world this tick, and only then: Supporting with the
   * ankle on its lock, or Departing with the toe where it was planted and
   * still down (within 1 mm of lock_position horizontally, at most 1 cm
   * above its planted height). A lock out of the leg's reach, a toe that
   * gives way or has lifted, the baselines, the level of detail without
   * leg repair, and a walking character's feet after a teleport until
   * their next plant: 0. */
  int32_t locked;
  gait_foot_contact contact_part;
  /* 0..1, continuous: 0 Flying, rising over Landing, 1 Supporting, falling
   * over Departing as the animation lifts the toe (0 when Flying starts),
   * for an engine that blends its own foot IK. */
  float contact;
  /* The contact point on the ground (world, m, y = 0): under the ankle's
   * lock (HEEL, FOOT) or the planted toe (TOE). Valid when locked; while in
   * contact but not pinned, the point under the posed ankle or toe. */
  float lock_position[3];
  float ankle_position[3];  /* world (m), after repair */
  float ik_residual;        /* m the ankle misses its goal by */
} gait_foot_state;

typedef enum gait_locomotion {
  GAIT_LOCOMOTION_WALKING = 0,
  GAIT_LOCOMOTION_STOPPING = 1, /* finishing its step */
  GAIT_LOCOMOTION_STANDING = 2, /* on both feet */
  GAIT_LOCOMOTION_FORCE_32 = 0x7fffffff
} gait_locomotion;

typedef struct gait_controller_state {
  uint32_t struct_size;     /* in: 0 or sizeof(gait_controller_state) */
  gait_locomotion locomotion;
  gait_vec2 position;       /* world (m): the root on the ground */
  float path_heading;       /* rad: where the path heads */
  float facing;             /* rad: the body's yaw (that of the root transform) */
  float speed;              /* m/s */
  float stopping_distance;  /* m it needs to come to a stand from now */
  float cycle_phase;        /* frames into the cycle, [0, frame_count); walking
                             * backward, of the cycle played in reverse (frame
                             * f of it is frame frame_count - f of the asset's) */
  gait_params params;       /* the deformation in use */
  float quality;            /* of the sample it came from, [0, 1] */
  gait_foot_state feet[2];  /* indexed by gait_side */
  int32_t last_tick_clamped;  /* 1 when the last tick's dt was > max_tick */
  int32_t last_tick_substeps;
} gait_controller_state;

/* Errors: INVALID_ARGUMENT (NULL, bad out->struct_size). */
GAIT_API gait_result gait_controller_get_state(const gait_controller* controller,
                                               gait_controller_state* out, gait_error* err);

/* *out = the asset the controller was made from (its joint names, parents
 * and envelope). Errors: INVALID_ARGUMENT (NULL). */
GAIT_API gait_result gait_controller_get_asset(const gait_controller* controller,
                                               const gait_asset** out, gait_error* err);

/* Back to standing at the desc's start position and heading, feet on the
 * ground. Errors: INVALID_ARGUMENT (NULL). */
GAIT_API gait_result gait_controller_reset(gait_controller* controller, gait_error* err);

/* Moves the character (walking or not) to `position` facing `heading`
 * without walking there; the feet unlock. A walking character's feet follow
 * their animation until each plants again (its next Supporting); a standing
 * one's plant at once where it now stands. Errors: INVALID_ARGUMENT (NULL,
 * non-finite; nothing changes). */
GAIT_API gait_result gait_controller_teleport(gait_controller* controller, gait_vec2 position,
                                              float heading, gait_error* err);

/* ---- engine integration: root motion, events, state, memory, batches --- */

/* How the reported root moved during the last tick: its translation over
 * the ground (world x, z, m) and its yaw change (rad, + = left, about +Y).
 * reset, teleport, set_position and load_state are not motion: after them
 * it is zero until the next tick. */
typedef struct gait_root_delta {
  gait_vec2 translation;
  float yaw;
} gait_root_delta;

/* Which way a change of direction of more than 90 degrees turns (smaller
 * ones always take the shorter way). SHORTER: a reversal (over 150 degrees)
 * that is already turning hard keeps its side; one from walking straight
 * turns left in the half cycle that starts as the left foot lands, right in
 * the other. */
typedef enum gait_turn_side {
  GAIT_TURN_SIDE_SHORTER = 0,
  GAIT_TURN_SIDE_LEFT = 1,  /* about +Y */
  GAIT_TURN_SIDE_RIGHT = 2,
  GAIT_TURN_SIDE_FORCE_32 = 0x7fffffff
} gait_turn_side;

/* `side` is a gait_turn_side (an int32_t, so that any value a caller
 * passes is well defined). Kept until changed (gait_controller_reset keeps
 * it too) and saved with the state. Errors: INVALID_ARGUMENT (NULL, not a
 * gait_turn_side: nothing changes). Added in 0.3. */
GAIT_API gait_result gait_controller_set_turn_side(gait_controller* controller, int32_t side,
                                                   gait_error* err);

/* What the last tick gave against what it was asked, so that a game can
 * react. Asked: the speed |velocity| (m/s); the turn rate the heading error
 * asks (turn_gain x error, halved within 10 degrees, before max_turn_rate;
 * rad/s, + left; 0 when not walking); the heading (rad). Given: the ground
 * speed and path turn rate of the parameters in use, and the chest's facing
 * averaged over the cycle, or where it faces when standing (where the legs
 * cannot face the way asked, the spine turns the chest further, up to 45
 * degrees per spine joint and 90 in all). A character standing and asked
 * to face more than 20 degrees away turns in place: it walks round a small
 * turn and stands again facing as asked (nothing is clamped meanwhile).
 * A clamped flag is 1 when what the controller is heading for falls
 * short of the asked value for good, not because it is still on its way:
 * the speed is capped (max_speed), slower than the slowest walk the asset
 * gives (the character stands) or outside the valid region (tolerance
 * 0.02 m/s + 2 %); the turn rate is over max_turn_rate or outside the valid
 * region (0.05 rad/s); the facing is beyond the valid region and the
 * spine's twist, or asked of a standing character within the 20 degrees
 * (2 degrees). All zero
 * before the first tick, after reset and load_state, and when a far
 * character only gathered the tick's dt (gait_lod.tick_interval). Added in
 * 0.3. */
typedef struct gait_steering_report {
  uint32_t struct_size; /* in: 0 or sizeof(gait_steering_report) */
  float asked_speed;
  float asked_turn_rate;
  float asked_heading;
  float given_speed;
  float given_turn_rate;
  float given_heading;
  int32_t speed_clamped;
  int32_t turn_rate_clamped;
  int32_t heading_clamped;
} gait_steering_report;

/* Errors: INVALID_ARGUMENT (NULL, bad out->struct_size). Added in 0.3. */
GAIT_API gait_result gait_controller_get_steering(const gait_controller* controller,
                                                  gait_steering_report* out, gait_error* err);

/* Errors: INVALID_ARGUMENT (NULL). */
GAIT_API gait_result gait_controller_get_root_delta(const gait_controller* controller,
                                                    gait_root_delta* out, gait_error* err);

/* Where the character really is now (world x, z), for an engine that moves
 * its capsule itself (physics, collisions): the reported root is there at
 * once, the body follows within 0.2 s without a jump, the locked feet stay
 * where they are in the world and a Landing or swinging foot goes with the
 * body.
 * Errors: INVALID_ARGUMENT (NULL, non-finite: nothing changes). */
GAIT_API gait_result gait_controller_set_position(gait_controller* controller, gait_vec2 position,
                                                  gait_error* err);

typedef enum gait_foot_event_type {
  GAIT_FOOT_EVENT_PLANT = 0, /* the heel strikes (LANDING starts) */
  GAIT_FOOT_EVENT_LIFT = 1,  /* the toe leaves the ground (FLYING starts) */
  GAIT_FOOT_EVENT_FORCE_32 = 0x7fffffff
} gait_foot_event_type;

/* A foot touching down or leaving the ground during the last tick. */
typedef struct gait_foot_event {
  gait_side side;
  gait_foot_event_type type;
  float time;          /* s into the tick, [0, dt] */
  float position[3];   /* the contact point on the ground (world, y = 0):
                        * for a plant, where the foot will lock (the goal
                        * its LANDING settles to; the animated ankle in the
                        * baseline modes); for a lift, the posed toe where it leaves */
  float speed;         /* m/s of the animated ankle over the world then */
  gait_foot_phase phase; /* LANDING for a plant, FLYING for a lift */
  float cycle_phase;   /* frames into the cycle, [0, frame_count) */
} gait_foot_event;

/* The last tick's footstep events, in time order (at most 32 a tick; a
 * longer tick keeps the first 32). Buffer rule: see
 * gait_asset_get_joint_parents (capacity 0 asks for the count). */
GAIT_API gait_result gait_controller_get_events(const gait_controller* controller,
                                                gait_foot_event* out, int32_t capacity,
                                                int32_t* out_count, gait_error* err);

/* Saves the controller's whole state (settings, level of detail, motion,
 * feet, pose and last tick's outputs) as a versioned byte blob
 * (docs/c-api.md, "Saved state"), for savegames, network replication and
 * rollback. *out_size = the blob's size in bytes; with capacity < that
 * size the result is BUFFER_TOO_SMALL and nothing else is written
 * (out may be NULL when capacity is 0). Errors: INVALID_ARGUMENT (NULL
 * controller or out_size, NULL out with capacity > 0). */
GAIT_API gait_result gait_controller_save_state(const gait_controller* controller, void* out,
                                                size_t capacity, size_t* out_size,
                                                gait_error* err);

/* Restores a blob of gait_controller_save_state() into a controller made
 * from the same asset with the same index options; it then ticks bit for
 * bit as the one saved. Errors (nothing changes): INVALID_ARGUMENT (NULL,
 * or a state of another asset or index: the message gives both
 * fingerprints), UNSUPPORTED (another state version), CORRUPT (bad tag,
 * size, checksum or value; the message gives the byte offset). */
GAIT_API gait_result gait_controller_load_state(gait_controller* controller, const void* data,
                                                size_t size, gait_error* err);

/* A new controller in the same state as `source` (same asset, settings,
 * start position, logger), allocated through `allocator` (NULL or both
 * hooks NULL = the source's). Errors: INVALID_ARGUMENT (NULL source or
 * out, one hook NULL), OUT_OF_MEMORY. */
GAIT_API gait_result gait_controller_clone(const gait_controller* source,
                                           const gait_allocator* allocator,
                                           gait_controller** out, gait_error* err);

/* Level of detail, per controller, changed at any time. */
typedef struct gait_lod {
  uint32_t struct_size; /* 0 or sizeof(gait_lod) */
  /* 1 = skip the leg repair (IK and leg clearance): the feet are the
   * animation's while the phases, locks and events go on, so that
   * going back to 0 is seamless. */
  int32_t skip_leg_repair;
  /* Tick at a lower rate: ticks only gather dt until this much (s) has
   * passed, then advance it at once. 0 = every tick; [0, 1]. */
  float tick_interval;
} gait_lod;

/* Errors: INVALID_ARGUMENT (NULL, bad struct_size, skip_leg_repair not 0
 * or 1, tick_interval outside [0, 1] or not finite: nothing changes). */
GAIT_API gait_result gait_controller_set_lod(gait_controller* controller, const gait_lod* lod,
                                             gait_error* err);

/* Bytes the controller holds (the handle, the C++ controller and its pose
 * arrays), all of them allocated through its hooks. Errors:
 * INVALID_ARGUMENT (NULL). */
GAIT_API gait_result gait_controller_get_memory_size(const gait_controller* controller,
                                                     size_t* out, gait_error* err);

/* Bytes the asset holds: its handle, the baked data (cycle, samples,
 * per-frame poses), the search index and FLANN's tree, and the envelope.
 * Errors: INVALID_ARGUMENT (NULL). */
GAIT_API gait_result gait_asset_get_memory_size(const gait_asset* asset, size_t* out,
                                                gait_error* err);

/* A job of a batch: ticks one slice of it. */
typedef void (*gait_job_func)(void* job_data, int32_t job_index);

/* The engine's job system: run() calls job(job_data, i) once for every i
 * in [0, job_count), on any of its threads, in any order, and returns when
 * all have returned. */
typedef struct gait_job_system {
  void (*run)(int32_t job_count, gait_job_func job, void* job_data, void* user_data);
  void* user_data;
} gait_job_system;

typedef struct gait_batch_desc {
  uint32_t struct_size; /* 0 or sizeof(gait_batch_desc) */
  /* Threads when jobs.run is NULL: 0 or 1 = the calling thread alone; n > 1
   * starts n - 1 threads for the call (1..64). */
  int32_t threads;
  /* Controllers per job; 0 = 64. */
  int32_t job_size;
  gait_job_system jobs; /* optional: the engine's own job system, or a
                         * gait_thread_pool's (gait_thread_pool_get_job_system) */
} gait_batch_desc;

/* gait_controller_tick_batch() split over threads or the engine's job
 * system (desc NULL = one thread). Entries are independent and the results
 * bit-identical to single ticks whatever the split; the controllers must
 * be distinct. The loggers of the controllers may be called from the
 * worker threads. Errors: as gait_controller_tick_batch, plus
 * INVALID_ARGUMENT (bad struct_size, threads outside 0..64, job_size < 0:
 * nothing is ticked). */
GAIT_API gait_result gait_controller_tick_batch_parallel(gait_controller* const* controllers,
                                                         const gait_tick_input* inputs,
                                                         size_t count, gait_result* results,
                                                         const gait_batch_desc* desc,
                                                         gait_error* err);

/* Threads kept from batch to batch, for callers without a job system of
 * their own: started once and asleep between batches, where threads = n in
 * gait_batch_desc starts n - 1 threads for every call (a cost that weighs
 * on small batches: BM_Crowd in tests/bench/batch_bench.cpp). The calling
 * thread of each batch takes jobs too, so a pool of `threads` starts
 * threads - 1. One batch runs at a time (a second caller waits); never run
 * a batch on the pool from inside one of its jobs. */
typedef struct gait_thread_pool gait_thread_pool;

typedef struct gait_thread_pool_desc {
  uint32_t struct_size; /* 0 or sizeof(gait_thread_pool_desc) */
  int32_t threads;      /* 1..64, the calling thread counted */
  /* For the handle. The threads, their stacks and the pool's few words of
   * state come from the system and C++ operator new. */
  gait_allocator allocator;
  gait_logger logger;
} gait_thread_pool_desc;

/* Errors: INVALID_ARGUMENT (NULL, bad struct_size, threads outside 1..64,
 * half an allocator), OUT_OF_MEMORY, UNSUPPORTED (the system refused a
 * thread; nothing is left running). */
GAIT_API gait_result gait_thread_pool_create(const gait_thread_pool_desc* desc,
                                             gait_thread_pool** out, gait_error* err);

/* Waits for a batch still running on it, then joins its threads. NULL is a
 * no-op. Every batch desc that names the pool must be done with it. */
GAIT_API gait_result gait_thread_pool_destroy(gait_thread_pool* pool);

/* The pool as a job system, to put in gait_batch_desc.jobs. It stays valid
 * until the pool is destroyed. Errors: INVALID_ARGUMENT (NULL). */
GAIT_API gait_result gait_thread_pool_get_job_system(gait_thread_pool* pool,
                                                     gait_job_system* out, gait_error* err);

/* ---- path follower ------------------------------------------------------ */

typedef struct gait_path_follower gait_path_follower;

/* Every float: 0 = the default given; otherwise finite and > 0. */
typedef struct gait_path_follower_desc {
  uint32_t struct_size;   /* 0 or sizeof(gait_path_follower_desc) */
  float speed;            /* cruise speed (m/s); 1.2 */
  float lookahead;        /* m ahead along the path that is steered at; 0.7 */
  float slow_radius;      /* m before the end where the speed ramps down; 1.0 */
  float min_speed;        /* m/s floor of that ramp; 0.3 */
  float arrive_radius;    /* m: closer than this to the end = arrived; 0.08 */
  float corner_slowdown;  /* speed factor at a 90-degree corner, (0, 1]; 0.4 */
  int32_t fixed_facing;   /* 1 = keep facing `facing` (strafe); 0 = face the velocity */
  float facing;           /* rad, with fixed_facing */
  gait_allocator allocator;
  gait_logger logger;
} gait_path_follower_desc;

/* Errors: INVALID_ARGUMENT (NULL, bad struct_size, a setting out of range),
 * OUT_OF_MEMORY. */
GAIT_API gait_result gait_path_follower_create(const gait_path_follower_desc* desc,
                                               gait_path_follower** out, gait_error* err);

/* NULL is a no-op. Always GAIT_RESULT_OK. */
GAIT_API gait_result gait_path_follower_destroy(gait_path_follower* follower);

/* Visit `waypoints` (count >= 1) in order, starting from `from` (usually the
 * character's position, gait_controller_state.position). Replaces any path.
 * Errors: INVALID_ARGUMENT (NULL, count < 1, a non-finite point: the old path
 * is kept), OUT_OF_MEMORY. */
GAIT_API gait_result gait_path_follower_set_path(gait_path_follower* follower, gait_vec2 from,
                                                 const gait_vec2* waypoints, int32_t count,
                                                 gait_error* err);

/* set_path with the single waypoint `target` (a click). */
GAIT_API gait_result gait_path_follower_set_target(gait_path_follower* follower, gait_vec2 from,
                                                   gait_vec2 target, gait_error* err);

typedef struct gait_follow_command {
  gait_vec2 velocity; /* desired world velocity (m/s) */
  float heading;      /* desired facing (rad) */
  int32_t arrived;    /* 1 once the end is reached (velocity is then 0) */
  float remaining;    /* m along the path to its end */
} gait_follow_command;

/* The command for `controller` where it is now, without ticking it: feed
 * it to gait_controller_tick_batch() to tick many characters at once.
 * Progress along the path advances, and on arrival the controller is told
 * where the path ends so that its last step lands there (hence the
 * non-const controller; nothing else of it changes). With no path: arrived,
 * velocity 0. Errors: INVALID_ARGUMENT (NULL). */
GAIT_API gait_result gait_path_follower_update(gait_path_follower* follower,
                                               gait_controller* controller,
                                               gait_follow_command* out, gait_error* err);

/* update(), then ticks the controller by dt with the command.
 * `out` is optional. Errors: INVALID_ARGUMENT (NULL, bad dt: nothing ticks). */
GAIT_API gait_result gait_path_follower_step(gait_path_follower* follower,
                                             gait_controller* controller, float dt,
                                             gait_follow_command* out, gait_error* err);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* GAIT_H_ */
