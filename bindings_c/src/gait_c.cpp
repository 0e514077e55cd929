// The C API (bindings_c/include/gait.h) over the C++ SDK.
//
// Every entry point catches every C++ exception (the C++ SDK reports errors
// by Status; what remains is std::bad_alloc from its containers) and turns
// it into a gait_result, so nothing unwinds into C.
#include "gait.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <memory_resource>
#include <new>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "gait/core/math.h"
#include "gait/core/status.h"
#include "gait/offline/asset_writer.h"
#include "gait/offline/output_file.h"
#include "gait/offline/bake.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/runtime/asset_file.h"
#include "gait/runtime/batch.h"
#include "gait/runtime/controller.h"
#include "gait/runtime/envelope.h"
#include "gait/runtime/motion_asset.h"
#include "gait/runtime/param_index.h"
#include "gait/runtime/path_follower.h"

namespace gait_c {

// A gait_allocator as a std::pmr::memory_resource: what the C++ SDK
// allocates for an object goes through the object's hooks. The hooks give
// malloc's alignment; a larger one (Gait asks for none) is made by
// over-allocating.
class HookResource final : public std::pmr::memory_resource {
 public:
  gait_allocator hooks{};

 private:
  void* do_allocate(size_t bytes, size_t align) override {
    const bool over = align > alignof(std::max_align_t);
    const size_t total = over ? bytes + align + sizeof(void*) : bytes;
    void* raw = hooks.alloc ? hooks.alloc(total ? total : 1, hooks.user_data)
                            : std::malloc(total ? total : 1);
    if (!raw) throw std::bad_alloc();
    if (!over) return raw;
    auto base = reinterpret_cast<uintptr_t>(raw) + sizeof(void*);
    base = (base + align - 1) & ~(static_cast<uintptr_t>(align) - 1);
    reinterpret_cast<void**>(base)[-1] = raw;
    return reinterpret_cast<void*>(base);
  }
  void do_deallocate(void* p, size_t, size_t align) override {
    if (!p) return;
    if (align > alignof(std::max_align_t)) p = static_cast<void**>(p)[-1];
    if (hooks.free) hooks.free(p, hooks.user_data);
    else std::free(p);
  }
  bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
};

}  // namespace gait_c

// The handles. They live in the global namespace because gait.h declares
// them there (as incomplete C structs).

struct gait_asset {
  gait_allocator allocator{};
  gait_logger logger{};
  std::shared_ptr<const gait::ParamIndex> index;
  gait_index_options options{};  // defaults filled in
  std::optional<gait::Envelope> envelope;  // of `index`
  // The caller's reference plus one per controller (gait_asset_destroy and
  // gait_controller_destroy release them; the last one frees).
  std::atomic<int> refs{1};
};

struct gait_controller {
  gait_allocator allocator{};
  gait_logger logger{};
  gait_asset* asset = nullptr;  // retained
  // The hooks for the C++ controller; declared before it, so it outlives it.
  gait_c::HookResource memory;
  std::unique_ptr<gait::Controller> controller;
  gait::Vec2 start_position{0.0f};
  float start_heading = 0.0f;
  gait::TickReport last_tick{};
};

struct gait_thread_pool {
  gait_allocator allocator{};
  gait_logger logger{};
  std::unique_ptr<gait::ThreadPool> pool;
};

struct gait_path_follower {
  gait_allocator allocator{};
  gait_logger logger{};
  gait_c::HookResource memory;
  gait::PathFollower follower{{}, &memory};
};

namespace {

using gait::Result;
using gait::Status;
using gait::StatusCode;
using gait::Vec2;

// ---- results and messages ------------------------------------------------

gait_result to_result(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return GAIT_RESULT_OK;
    case StatusCode::kInvalidArgument: return GAIT_RESULT_INVALID_ARGUMENT;
    case StatusCode::kNotFound: return GAIT_RESULT_NOT_FOUND;
    case StatusCode::kParseError: return GAIT_RESULT_PARSE_ERROR;
    case StatusCode::kUnsupported: return GAIT_RESULT_UNSUPPORTED;
    case StatusCode::kIoError: return GAIT_RESULT_IO_ERROR;
    case StatusCode::kCorrupt: return GAIT_RESULT_CORRUPT;
    case StatusCode::kOutOfRange: return GAIT_RESULT_OUT_OF_RANGE;
    case StatusCode::kInternal: return GAIT_RESULT_INTERNAL;
  }
  return GAIT_RESULT_INTERNAL;
}

// Copies `text` into the caller's buffer, truncated at a UTF-8 character
// boundary, always NUL-terminated when there is room for the NUL.
void write_message(gait_error* err, const char* text, size_t length) {
  err->message_length = length;
  if (!err->message || err->message_capacity == 0) return;
  size_t n = std::min(length, err->message_capacity - 1);
  if (n < length) {
    // Do not cut a multi-byte character: back off over continuation bytes.
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0u) == 0x80u) --n;
  }
  std::memcpy(err->message, text, n);
  err->message[n] = '\0';
}

// One API call: where errors go (the caller's gait_error and the object's
// logger, once the object is known) and what the messages are prefixed with.
struct Call {
  const char* fn;
  gait_error* err;
  const gait_logger* logger = nullptr;

  Call(const char* name, gait_error* e) : fn(name), err(e) {
    if (err) {
      err->result = GAIT_RESULT_OK;
      write_message(err, "", 0);
    }
  }

  gait_result ok() const { return GAIT_RESULT_OK; }

  // `quiet`: an answer rather than an error (not logged).
  gait_result fail(gait_result r, const std::string& detail, bool quiet = false) const {
    const std::string text = std::string(fn) + ": " + detail;
    if (err) {
      err->result = r;
      write_message(err, text.c_str(), text.size());
    }
    if (!quiet && logger && logger->func) logger->func(GAIT_LOG_LEVEL_ERROR, text.c_str(), logger->user_data);
    return r;
  }
  gait_result fail(const Status& s, bool quiet = false) const {
    return fail(to_result(s.code()), s.message(), quiet);
  }

  void log(gait_log_level level, const char* format, ...) const
#if defined(__GNUC__)
      __attribute__((format(printf, 3, 4)))
#endif
  {
    if (!logger || !logger->func) return;
    char buf[512];
    const int prefix = std::snprintf(buf, sizeof buf, "%s: ", fn);
    va_list args;
    va_start(args, format);
    std::vsnprintf(buf + prefix, sizeof buf - static_cast<size_t>(prefix), format, args);
    va_end(args);
    logger->func(level, buf, logger->user_data);
  }
};

// Runs `body` and turns anything it throws into a result.
template <class F>
gait_result guarded(Call& call, F&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    try {
      return call.fail(GAIT_RESULT_OUT_OF_MEMORY, "out of memory");
    } catch (...) {
      if (call.err) call.err->result = GAIT_RESULT_OUT_OF_MEMORY;
      return GAIT_RESULT_OUT_OF_MEMORY;
    }
  } catch (const std::exception& e) {
    try {
      return call.fail(GAIT_RESULT_INTERNAL, std::string("internal error: ") + e.what());
    } catch (...) {
      return GAIT_RESULT_INTERNAL;
    }
  } catch (...) {
    try {
      return call.fail(GAIT_RESULT_INTERNAL, "internal error: unknown exception");
    } catch (...) {
      return GAIT_RESULT_INTERNAL;
    }
  }
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// ---- allocation through the hooks ----------------------------------------

gait_result check_allocator(const Call& call, const gait_allocator& a, const char* field) {
  if ((a.alloc == nullptr) != (a.free == nullptr))
    return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                     std::string(field) + ": give both alloc and free, or neither");
  return GAIT_RESULT_OK;
}

void* hook_alloc(const gait_allocator& a, size_t size) {
  return a.alloc ? a.alloc(size, a.user_data) : std::malloc(size);
}

void hook_free(const gait_allocator& a, void* p) {
  if (!p) return;
  if (a.free) a.free(p, a.user_data);
  else std::free(p);
}

// Constructs a T in memory from the hooks; nullptr when they have none. A
// throwing constructor gives the memory back before the exception leaves.
template <class T>
T* make_with(const gait_allocator& a) {
  void* p = hook_alloc(a, sizeof(T));
  if (!p) return nullptr;
  try {
    return new (p) T();
  } catch (...) {
    hook_free(a, p);
    throw;
  }
}

template <class T>
void destroy_with(T* p) {
  const gait_allocator a = p->allocator;  // copy: *p is gone after ~T
  p->~T();
  hook_free(a, p);
}

void destroy_asset(gait_asset* a) { destroy_with(a); }

void release_asset(gait_asset* a) {
  if (a->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) destroy_asset(a);
}

// ---- checks ----------------------------------------------------------------

gait_result check_struct_size(const Call& call, uint32_t got, size_t want, const char* type) {
  if (got != 0 && got != want)
    return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                     std::string(type) + ".struct_size is " + std::to_string(got) +
                         "; expected 0 or sizeof(" + type + ") = " + std::to_string(want) +
                         " (was the caller built against another gait.h?)");
  return GAIT_RESULT_OK;
}

bool finite(float v) { return std::isfinite(v); }

#define GAIT_C_TRY(expr)                        \
  do {                                          \
    const gait_result gait_c_r_ = (expr);       \
    if (gait_c_r_ != GAIT_RESULT_OK) return gait_c_r_; \
  } while (0)

// ---- conversions -------------------------------------------------------------

void to_c(const gait::Transform& t, gait_transform* out) {
  out->translation[0] = t.translation.x;
  out->translation[1] = t.translation.y;
  out->translation[2] = t.translation.z;
  out->rotation[0] = t.rotation.x;
  out->rotation[1] = t.rotation.y;
  out->rotation[2] = t.rotation.z;
  out->rotation[3] = t.rotation.w;
  out->scale[0] = t.scale.x;
  out->scale[1] = t.scale.y;
  out->scale[2] = t.scale.z;
}

void to_c(const gait::Vec3& v, float out[3]) {
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}

gait_param_axis to_c(const gait::ParamAxis& a) { return {a.min, a.max, a.count}; }

// A range, or {0, 0, 0} when there is none.
gait_range to_c(const Result<gait::MotionRange>& r) {
  if (!r.ok()) return {0.0f, 0.0f, 0};
  return {r->min, r->max, r->sample_count};
}

// A C box axis, or the default axis when its count is 0.
gait::ParamAxis from_c(const gait_param_axis& a, const gait::ParamAxis& fallback) {
  if (a.count == 0) return fallback;
  return {a.min, a.max, a.count};
}

// ---- index options -------------------------------------------------------------

gait_result index_options(const Call& call, const gait_index_options& in, const char* field,
                          gait::ParamIndexOptions* out, gait_index_options* filled) {
  gait::ParamIndexOptions o;
  // A non-finite number is INVALID_ARGUMENT, a finite one outside its
  // limits OUT_OF_RANGE (gait.h, gait_result).
  if (in.min_quality != 0.0f) {
    if (!finite(in.min_quality))
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       std::string(field) + ".min_quality must be a finite number in (0, 1], got " +
                           num(in.min_quality));
    if (!(in.min_quality > 0.0f && in.min_quality <= 1.0f))
      return call.fail(GAIT_RESULT_OUT_OF_RANGE, std::string(field) +
                                                     ".min_quality must be in (0, 1] (0 = every valid sample), got " +
                                                     num(in.min_quality));
    o.min_quality = in.min_quality;
  }
  if (in.neighbours != 0) {
    if (in.neighbours < 1 || in.neighbours > gait::ParamIndex::kMaxNeighbours)
      return call.fail(GAIT_RESULT_OUT_OF_RANGE,
                       std::string(field) + ".neighbours must be in 1.." +
                           std::to_string(gait::ParamIndex::kMaxNeighbours) + " (0 = " +
                           std::to_string(gait::ParamIndexOptions{}.k) + "), got " +
                           std::to_string(in.neighbours));
    o.k = in.neighbours;
  }
  if (in.quality_weight != 0.0f) {
    if (!finite(in.quality_weight))
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       std::string(field) + ".quality_weight must be finite, got " +
                           num(in.quality_weight));
    o.quality_weight = std::max(0.0f, in.quality_weight);
  }
  if (in.stride_weight != 0.0f) {
    if (!finite(in.stride_weight))
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       std::string(field) + ".stride_weight must be finite, got " +
                           num(in.stride_weight));
    o.stride_weight = std::max(0.0f, in.stride_weight);
  }
  *out = o;
  *filled = {o.min_quality, o.k, o.quality_weight, o.stride_weight};
  return GAIT_RESULT_OK;
}

// Wraps a built index into a new handle (hooks already checked).
gait_result finish_asset(const Call& call, std::shared_ptr<const gait::ParamIndex> index,
                         const gait_index_options& filled, const gait_allocator& allocator,
                         const gait_logger& logger, gait_asset** out) {
  gait_asset* a = make_with<gait_asset>(allocator);
  if (!a) return call.fail(GAIT_RESULT_OUT_OF_MEMORY, "the allocator returned NULL");
  a->allocator = allocator;
  a->logger = logger;
  a->options = filled;
  a->index = std::move(index);
  a->envelope.emplace(a->index);
  *out = a;
  return GAIT_RESULT_OK;
}

gait_result build_index(const Call& call, std::shared_ptr<const gait::MotionAsset> asset,
                        const gait_index_options& in, const char* field,
                        const gait_allocator& allocator, const gait_logger& logger,
                        gait_asset** out) {
  gait::ParamIndexOptions io;
  gait_index_options filled;
  GAIT_C_TRY(index_options(call, in, field, &io, &filled));
  Result<std::shared_ptr<const gait::ParamIndex>> index = gait::ParamIndex::build(asset, io);
  if (!index.ok()) return call.fail(index.status());
  return finish_asset(call, std::move(index).value(), filled, allocator, logger, out);
}

// ---- controller settings ------------------------------------------------------

// A controller setting: 0 keeps the default, anything else must be > 0.
gait_result setting(const Call& call, float v, float* out, const char* name) {
  if (v == 0.0f) return GAIT_RESULT_OK;
  if (!finite(v) || v < 0.0f)
    return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                     std::string("gait_controller_desc.") + name +
                         " must be finite and > 0 (0 = the default), got " + num(v));
  *out = v;
  return GAIT_RESULT_OK;
}

gait_result require(const Call& call, const void* p, const char* what) {
  if (!p) return call.fail(GAIT_RESULT_INVALID_ARGUMENT, std::string(what) + " is NULL");
  return GAIT_RESULT_OK;
}

gait_result buffer_args(const Call& call, const void* buffer, int32_t capacity,
                        const int32_t* out_count) {
  GAIT_C_TRY(require(call, out_count, "out_count"));
  if (capacity < 0)
    return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                     "capacity must be >= 0, got " + std::to_string(capacity));
  if (capacity > 0 && !buffer)
    return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                     "the buffer is NULL but capacity is " + std::to_string(capacity));
  return GAIT_RESULT_OK;
}

// Writes *out_count = needed; BUFFER_TOO_SMALL when capacity < needed.
gait_result fit(const Call& call, int32_t capacity, int32_t needed, int32_t* out_count,
                const char* what) {
  *out_count = needed;
  if (capacity < needed)
    return call.fail(GAIT_RESULT_BUFFER_TOO_SMALL,
                     std::string(what) + ": capacity " + std::to_string(capacity) + " < " +
                         std::to_string(needed) + " needed",
                     /*quiet=*/true);
  return GAIT_RESULT_OK;
}

gait_result validate_settings(const Call& call, const gait::ControllerSettings& s) {
  const Status ok = gait::validate(s);
  if (!ok.ok()) return call.fail(ok);
  return GAIT_RESULT_OK;
}

// `entry` >= 0 names the batch entry in the message. Allocation-free on
// success.
gait_result tick_one(const Call& call, gait_controller* c, const gait_tick_input& in,
                     int64_t entry = -1) {
  gait::TickReport report;
  const Status s =
      c->controller->tick(in.dt, Vec2(in.velocity.x, in.velocity.z), in.heading, &report);
  if (!s.ok()) {
    if (entry < 0) return call.fail(to_result(s.code()), s.message());
    std::string detail = "[";
    detail += std::to_string(entry);
    detail += "]: ";
    detail += s.message();
    return call.fail(to_result(s.code()), detail);
  }
  c->last_tick = report;
  if (report.clamped)
    call.log(GAIT_LOG_LEVEL_WARNING, "dt %g s was clamped to max_tick", static_cast<double>(in.dt));
  return GAIT_RESULT_OK;
}

}  // namespace

// ==== version and results =====================================================

extern "C" {

GAIT_API const char* gait_result_string(gait_result result) {
  switch (result) {
    case GAIT_RESULT_OK: return "GAIT_RESULT_OK: success";
    case GAIT_RESULT_INVALID_ARGUMENT:
      return "GAIT_RESULT_INVALID_ARGUMENT: a NULL pointer, bad struct_size or non-finite number";
    case GAIT_RESULT_NOT_FOUND: return "GAIT_RESULT_NOT_FOUND: no such file, joint, clip or sample";
    case GAIT_RESULT_PARSE_ERROR: return "GAIT_RESULT_PARSE_ERROR: malformed input file";
    case GAIT_RESULT_UNSUPPORTED: return "GAIT_RESULT_UNSUPPORTED: valid input Gait cannot handle";
    case GAIT_RESULT_IO_ERROR: return "GAIT_RESULT_IO_ERROR: the OS refused a read or write";
    case GAIT_RESULT_CORRUPT: return "GAIT_RESULT_CORRUPT: the asset file failed its checks";
    case GAIT_RESULT_OUT_OF_RANGE: return "GAIT_RESULT_OUT_OF_RANGE: a number outside its limits";
    case GAIT_RESULT_BUFFER_TOO_SMALL:
      return "GAIT_RESULT_BUFFER_TOO_SMALL: the buffer's capacity is below the needed count";
    case GAIT_RESULT_OUT_OF_MEMORY: return "GAIT_RESULT_OUT_OF_MEMORY: an allocation failed";
    case GAIT_RESULT_INTERNAL: return "GAIT_RESULT_INTERNAL: a bug in Gait; please report it";
    case GAIT_RESULT_FORCE_32: break;
  }
  return "unknown gait_result";
}

GAIT_API uint32_t gait_get_version(void) { return GAIT_VERSION; }

// ==== asset ==================================================================

GAIT_API gait_result gait_asset_load(const gait_asset_load_desc* desc, gait_asset** out,
                                     gait_error* err) {
  Call call("gait_asset_load", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, desc, "desc"));
    GAIT_C_TRY(require(call, out, "out"));
    GAIT_C_TRY(check_struct_size(call, desc->struct_size, sizeof(gait_asset_load_desc),
                                 "gait_asset_load_desc"));
    GAIT_C_TRY(check_allocator(call, desc->allocator, "gait_asset_load_desc.allocator"));
    call.logger = &desc->logger;
    if (!desc->data && (!desc->path || !desc->path[0]))
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT, "gait_asset_load_desc needs a path or data");
    Result<std::shared_ptr<const gait::MotionAsset>> asset =
        desc->data ? gait::read_motion_asset(
                         std::span(static_cast<const uint8_t*>(desc->data), desc->size), "<memory>")
                   : gait::load_motion_asset(desc->path);
    if (!asset.ok()) return call.fail(asset.status());
    gait_asset* a = nullptr;
    GAIT_C_TRY(build_index(call, *asset, desc->index, "gait_asset_load_desc.index", desc->allocator,
                           desc->logger, &a));
    call.log(GAIT_LOG_LEVEL_INFO, "loaded %s: %d joints, %d frames, %d samples (%d valid, %d indexed)",
             desc->data ? "<memory>" : desc->path, a->index->asset().cycle().joint_count(),
             a->index->asset().cycle().frame_count,
             static_cast<int>(a->index->asset().samples().size()),
             a->index->asset().valid_sample_count(), a->index->size());
    *out = a;
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_bake(const gait_asset_bake_desc* desc, gait_asset** out,
                                     gait_error* err) {
  Call call("gait_asset_bake", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, desc, "desc"));
    GAIT_C_TRY(require(call, out, "out"));
    // The frame range was appended to the desc: the struct_size of a header
    // without it is accepted too, and reads as the whole clip.
    constexpr size_t kBakeDescBeforeFrames = offsetof(gait_asset_bake_desc, first_frame);
    const bool has_frames = desc->struct_size != kBakeDescBeforeFrames;
    if (has_frames)
      GAIT_C_TRY(check_struct_size(call, desc->struct_size, sizeof(gait_asset_bake_desc),
                                   "gait_asset_bake_desc"));
    const int32_t first_frame = has_frames ? desc->first_frame : 0;
    const int32_t last_frame = has_frames ? desc->last_frame : 0;
    if (first_frame < 0 || (last_frame > 0 && last_frame < first_frame))
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_asset_bake_desc.first_frame must be >= 0 and last_frame >= "
                       "first_frame (or <= 0 for the clip's end); got " +
                           std::to_string(first_frame) + " and " + std::to_string(last_frame));
    GAIT_C_TRY(check_allocator(call, desc->allocator, "gait_asset_bake_desc.allocator"));
    call.logger = &desc->logger;
    // Check the cheap options before the expensive work.
    gait::ParamIndexOptions io_check;
    gait_index_options filled_check;
    GAIT_C_TRY(index_options(call, desc->index, "gait_asset_bake_desc.index", &io_check,
                             &filled_check));
    if (desc->threads < 0)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_asset_bake_desc.threads must be >= 0 (0 = all), got " +
                           std::to_string(desc->threads));
    gait::BakeOptions bo;
    const gait::ParamBox defaults;
    bo.box.turn = from_c(desc->box.turn, defaults.turn);
    bo.box.stride = from_c(desc->box.stride, defaults.stride);
    bo.box.facing = from_c(desc->box.facing, defaults.facing);
    bo.box.cadence = from_c(desc->box.cadence, defaults.cadence);
    bo.box.refine_levels = desc->box.refine_levels == 0 ? defaults.refine_levels
                           : desc->box.refine_levels < 0 ? 0
                                                         : desc->box.refine_levels;
    if (const Status box = gait::validate(bo.box); !box.ok())
      return call.fail(to_result(box.code()), "gait_asset_bake_desc." + box.message());
    if (desc->bvh_up < GAIT_UP_AXIS_AUTO || desc->bvh_up > GAIT_UP_AXIS_Z)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_asset_bake_desc.bvh_up is not a gait_up_axis: " +
                           std::to_string(static_cast<int>(desc->bvh_up)));
    if (!finite(desc->bvh_scale) || desc->bvh_scale < 0.0f)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_asset_bake_desc.bvh_scale must be finite and >= 0 (0 = detect), got " +
                           num(desc->bvh_scale));

    // 1. Import, legs, cycle.
    const bool builtin = !desc->source_path || !desc->source_path[0];
    if (desc->clip_name && desc->clip_name[0]) {
      const std::string ext = gait::lower_extension(builtin ? "" : desc->source_path);
      if (ext != ".gltf" && ext != ".glb")
        return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                         std::string("gait_asset_bake_desc.clip_name '") + desc->clip_name +
                             "' chooses a glTF animation, but " +
                             (builtin ? std::string("the built-in walker has one clip")
                                      : std::string(desc->source_path) +
                                            " is not a glTF file (a BVH holds one clip)"));
    }
    gait::CycleSource src;
    if (!builtin) src.path = desc->source_path;
    if (desc->clip_name) src.import.gltf.clip_name = desc->clip_name;
    src.import.bvh.scale = desc->bvh_scale;
    src.import.bvh.up = desc->bvh_up == GAIT_UP_AXIS_Y   ? gait::UpAxis::kY
                        : desc->bvh_up == GAIT_UP_AXIS_Z ? gait::UpAxis::kZ
                                                         : gait::UpAxis::kAuto;
    if (desc->legs) src.legs = desc->legs;
    src.legs_field = "gait_asset_bake_desc.legs";
    src.analysis.first_frame = first_frame;
    src.analysis.last_frame = last_frame <= 0 ? -1 : last_frame;
    Result<gait::LoadedCycle> loaded = gait::import_and_analyze(src);
    if (!loaded.ok()) return call.fail(loaded.status());
    const gait::Character& character = loaded->character;
    const gait::CycleAnalysis* analysis = &loaded->analysis;
    const gait::CycleReport& rep = analysis->report;
    call.log(GAIT_LOG_LEVEL_INFO, "%s: cycle of %d frames at %.1f fps, %.2f m/s, stride %.2f m",
             character.source.c_str(), rep.frames, static_cast<double>(rep.fps),
             static_cast<double>(rep.speed_mps), static_cast<double>(rep.stride_length_m));
    // 4. Bake.
    bo.threads = desc->threads;
    if (desc->progress) {
      const gait_progress_func fn = desc->progress;
      void* user = desc->progress_user_data;
      bo.progress = [fn, user](int done, int total) { fn(done, total, user); };
    }
    Result<gait::BakeResult> baked = gait::bake(analysis->cycle, bo);
    if (!baked.ok()) return call.fail(baked.status());
    const gait::BakeStats& st = baked->stats;
    call.log(GAIT_LOG_LEVEL_INFO, "baked %d samples (%d grid + %d refined), %d valid, in %.2f s on %d threads",
             st.samples, st.grid_samples, st.refined_samples, st.valid, st.seconds, st.threads);
    // 5. Index.
    gait_asset* a = nullptr;
    GAIT_C_TRY(build_index(call, baked->asset, desc->index, "gait_asset_bake_desc.index",
                           desc->allocator, desc->logger, &a));
    *out = a;
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_destroy(gait_asset* asset) {
  if (asset) release_asset(asset);  // ~gait_asset cannot throw
  return GAIT_RESULT_OK;
}

GAIT_API gait_result gait_asset_save(const gait_asset* asset, const char* path, gait_error* err) {
  Call call("gait_asset_save", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(require(call, path, "path"));
    if (!path[0]) return call.fail(GAIT_RESULT_INVALID_ARGUMENT, "path is empty");
    const Status s = gait::write_motion_asset(asset->index->asset(), path);
    if (!s.ok()) return call.fail(s);
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_get_info(const gait_asset* asset, gait_asset_info* out,
                                         gait_error* err) {
  Call call("gait_asset_get_info", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(require(call, out, "out"));
    GAIT_C_TRY(check_struct_size(call, out->struct_size, sizeof(gait_asset_info), "gait_asset_info"));
    const gait::MotionAsset& m = asset->index->asset();
    const gait::Cycle& c = m.cycle();
    gait_asset_info info;
    std::memset(&info, 0, sizeof info);
    info.struct_size = sizeof(gait_asset_info);
    info.joint_count = c.joint_count();
    info.frame_count = c.frame_count;
    info.fps = c.fps;
    info.cycle_duration = c.duration();
    info.cycle_length = c.cycle_length();
    info.neutral_speed = c.duration() > 0.0f ? c.cycle_length() / c.duration() : 0.0f;
    info.sample_count = static_cast<int32_t>(m.samples().size());
    info.valid_sample_count = m.valid_sample_count();
    info.indexed_sample_count = asset->index->size();
    info.index = asset->options;
    info.box = {to_c(m.box().turn), to_c(m.box().stride), to_c(m.box().facing),
                to_c(m.box().cadence), m.box().refine_levels};
    info.legs.hips = c.legs.hips;
    for (int s = 0; s < 2; ++s) {
      info.legs.upper[s] = c.legs.legs[s].upper;
      info.legs.lower[s] = c.legs.legs[s].lower;
      info.legs.foot[s] = c.legs.legs[s].foot;
      info.legs.toe[s] = c.legs.legs[s].toe;
    }
    const gait::EnvelopeTolerances& tol = asset->envelope->tolerances();
    info.turn_rate_tolerance = tol.turn_rate;
    info.speed_tolerance = tol.speed;
    info.facing_tolerance = tol.facing;
    info.motion_tolerance = tol.motion;
    *out = info;
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_get_joint_name(const gait_asset* asset, int32_t joint,
                                               const char** out_name, gait_error* err) {
  Call call("gait_asset_get_joint_name", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(require(call, out_name, "out_name"));
    const gait::Skeleton& sk = asset->index->asset().cycle().skeleton;
    if (joint < 0 || joint >= sk.joint_count())
      return call.fail(GAIT_RESULT_OUT_OF_RANGE, "joint " + std::to_string(joint) +
                                                     " is outside [0, " +
                                                     std::to_string(sk.joint_count()) + ")");
    *out_name = sk.names[static_cast<size_t>(joint)].c_str();
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_find_joint(const gait_asset* asset, const char* name,
                                           int32_t* out_joint, gait_error* err) {
  Call call("gait_asset_find_joint", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(require(call, name, "name"));
    GAIT_C_TRY(require(call, out_joint, "out_joint"));
    const int j = asset->index->asset().cycle().skeleton.find(name);
    if (j == gait::kNoJoint)
      return call.fail(GAIT_RESULT_NOT_FOUND, std::string("no joint is named '") + name + "'");
    *out_joint = j;
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_get_joint_parents(const gait_asset* asset, int32_t* parents,
                                                  int32_t capacity, int32_t* out_count,
                                                  gait_error* err) {
  Call call("gait_asset_get_joint_parents", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(buffer_args(call, parents, capacity, out_count));
    const gait::Skeleton& sk = asset->index->asset().cycle().skeleton;
    GAIT_C_TRY(fit(call, capacity, sk.joint_count(), out_count, "parents"));
    for (int i = 0; i < sk.joint_count(); ++i) parents[i] = sk.parents[static_cast<size_t>(i)];
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_get_rest_pose(const gait_asset* asset, gait_transform* out,
                                              int32_t capacity, int32_t* out_count,
                                              gait_error* err) {
  Call call("gait_asset_get_rest_pose", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(buffer_args(call, out, capacity, out_count));
    const gait::Skeleton& sk = asset->index->asset().cycle().skeleton;
    GAIT_C_TRY(fit(call, capacity, sk.joint_count(), out_count, "rest pose"));
    for (int i = 0; i < sk.joint_count(); ++i) to_c(sk.rest[static_cast<size_t>(i)], &out[i]);
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_get_samples(const gait_asset* asset, gait_sample* out,
                                            int32_t capacity, int32_t* out_count,
                                            gait_error* err) {
  Call call("gait_asset_get_samples", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(buffer_args(call, out, capacity, out_count));
    const auto samples = asset->index->asset().samples();
    GAIT_C_TRY(fit(call, capacity, static_cast<int32_t>(samples.size()), out_count, "samples"));
    for (size_t i = 0; i < samples.size(); ++i) {
      const gait::QualitySample& q = samples[i];
      gait_sample& o = out[i];
      o.params = {q.params.turn, q.params.stride, q.params.facing, q.params.cadence};
      o.outcome = {q.outcome.speed_along, q.outcome.speed_across, q.outcome.turn_rate,
                   q.outcome.facing_offset};
      o.quality = q.quality;
      o.reason = static_cast<gait_discard_reason>(static_cast<int>(q.reason));
      o.indexed = asset->index->holds(static_cast<int>(i)) ? 1 : 0;
      o.terms = {q.terms.reach, q.terms.continuity, q.terms.clearance, q.terms.timing};
    }
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_speed_range(const gait_asset* asset, float turn_rate,
                                            gait_range* out, gait_error* err) {
  Call call("gait_asset_speed_range", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(require(call, out, "out"));
    const Result<gait::MotionRange> r = asset->envelope->speed_range(turn_rate);
    *out = to_c(r);
    if (!r.ok()) return call.fail(r.status(), /*quiet=*/r.status().code() == StatusCode::kNotFound);
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_turn_rate_range(const gait_asset* asset, float speed,
                                                gait_range* out, gait_error* err) {
  Call call("gait_asset_turn_rate_range", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(require(call, out, "out"));
    const Result<gait::MotionRange> r = asset->envelope->turn_rate_range(speed);
    *out = to_c(r);
    if (!r.ok()) return call.fail(r.status(), /*quiet=*/r.status().code() == StatusCode::kNotFound);
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_check_motion(const gait_asset* asset, const gait_motion* motion,
                                             gait_motion_check* out, gait_error* err) {
  Call call("gait_asset_check_motion", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(require(call, motion, "motion"));
    GAIT_C_TRY(require(call, out, "out"));
    const Result<gait::MotionCheck> m =
        asset->envelope->check_motion(motion->speed, motion->turn_rate, motion->facing_offset);
    if (!m.ok()) return call.fail(m.status());
    gait_motion_check r;
    r.distance = m->distance;
    r.valid = m->valid ? 1 : 0;
    r.quality = m->quality;
    r.nearest = {m->speed, m->turn_rate, m->facing};
    r.sample = m->sample;
    *out = r;
    return call.ok();
  });
}

// ==== controller =============================================================

GAIT_API gait_result gait_controller_create(const gait_controller_desc* desc,
                                            gait_controller** out, gait_error* err) {
  Call call("gait_controller_create", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, desc, "desc"));
    GAIT_C_TRY(require(call, out, "out"));
    // The desc before 0.2 ended at `logger` (root_motion was appended).
    constexpr size_t kDescV1 = offsetof(gait_controller_desc, root_motion);
    if (desc->struct_size != kDescV1)
      GAIT_C_TRY(check_struct_size(call, desc->struct_size, sizeof(gait_controller_desc),
                                   "gait_controller_desc"));
    gait_controller_desc full;
    std::memset(&full, 0, sizeof full);
    std::memcpy(&full, desc, desc->struct_size == 0 ? sizeof full : desc->struct_size);
    desc = &full;
    GAIT_C_TRY(require(call, desc->asset, "gait_controller_desc.asset"));
    gait_asset* asset = const_cast<gait_asset*>(desc->asset);
    GAIT_C_TRY(check_allocator(call, desc->allocator, "gait_controller_desc.allocator"));
    const bool own_allocator = desc->allocator.alloc != nullptr;
    const gait_allocator allocator = own_allocator ? desc->allocator : asset->allocator;
    const gait_logger logger = desc->logger.func ? desc->logger : asset->logger;
    call.logger = &logger;
    if (desc->mode < GAIT_CONTROLLER_MODE_GAIT || desc->mode > GAIT_CONTROLLER_MODE_BASELINE_B1)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_controller_desc.mode is not a gait_controller_mode: " +
                           std::to_string(static_cast<int>(desc->mode)));
    if (desc->root_motion != GAIT_ROOT_MOTION_PELVIS && desc->root_motion != GAIT_ROOT_MOTION_PATH)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_controller_desc.root_motion is not a gait_root_motion: " +
                           std::to_string(desc->root_motion));
    gait::ControllerSettings s;
    s.root_motion = desc->root_motion == GAIT_ROOT_MOTION_PATH ? gait::RootMotion::kPath
                                                               : gait::RootMotion::kPelvis;
    s.mode = desc->mode == GAIT_CONTROLLER_MODE_BASELINE_B0   ? gait::ControllerMode::kPlaybackNoRepair
             : desc->mode == GAIT_CONTROLLER_MODE_BASELINE_B1 ? gait::ControllerMode::kDeformNoRepair
                                                              : gait::ControllerMode::kGait;
    if (!finite(desc->max_speed) || desc->max_speed < 0.0f)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_controller_desc.max_speed must be finite and >= 0 (0 = no cap), got " +
                           num(desc->max_speed));
    s.max_speed = desc->max_speed;
    GAIT_C_TRY(setting(call, desc->turn_gain, &s.turn_gain, "turn_gain"));
    GAIT_C_TRY(setting(call, desc->max_turn_rate, &s.max_turn_rate, "max_turn_rate"));
    GAIT_C_TRY(setting(call, desc->smoothing_time, &s.smoothing_time, "smoothing_time"));
    GAIT_C_TRY(setting(call, desc->stand_speed, &s.stand_speed, "stand_speed"));
    GAIT_C_TRY(setting(call, desc->max_substep, &s.max_substep, "max_substep"));
    GAIT_C_TRY(setting(call, desc->max_tick, &s.max_tick, "max_tick"));
    GAIT_C_TRY(setting(call, desc->requery_interval, &s.requery_interval, "requery_interval"));
    GAIT_C_TRY(setting(call, desc->stride_rate, &s.stride_rate, "stride_rate"));
    GAIT_C_TRY(setting(call, desc->turn_rate, &s.turn_rate, "turn_rate"));
    GAIT_C_TRY(setting(call, desc->facing_rate, &s.facing_rate, "facing_rate"));
    GAIT_C_TRY(setting(call, desc->cadence_rate, &s.cadence_rate, "cadence_rate"));
    if (!finite(desc->start_position.x) || !finite(desc->start_position.z) ||
        !finite(desc->start_heading))
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_controller_desc.start_position and start_heading must be finite");
    GAIT_C_TRY(validate_settings(call, s));
    gait_controller* c = make_with<gait_controller>(allocator);
    if (!c) return call.fail(GAIT_RESULT_OUT_OF_MEMORY, "the allocator returned NULL");
    c->allocator = allocator;
    c->logger = logger;
    c->memory.hooks = allocator;
    Result<std::unique_ptr<gait::Controller>> made = [&] {
      try {
        return gait::Controller::create(asset->index, s, &c->memory);
      } catch (...) {
        destroy_with(c);
        throw;
      }
    }();
    if (!made.ok()) {
      destroy_with(c);
      return call.fail(made.status());
    }
    c->controller = std::move(made).value();
    c->start_position = Vec2(desc->start_position.x, desc->start_position.z);
    c->start_heading = desc->start_heading;
    // reset() stands at the origin; the start may be elsewhere.
    const Status t = c->controller->teleport(c->start_position, c->start_heading);
    if (!t.ok()) {
      destroy_with(c);
      return call.fail(t);
    }
    asset->refs.fetch_add(1, std::memory_order_relaxed);
    c->asset = asset;
    *out = c;
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_destroy(gait_controller* controller) {
  if (!controller) return GAIT_RESULT_OK;
  gait_asset* asset = controller->asset;
  destroy_with(controller);
  if (asset) release_asset(asset);
  return GAIT_RESULT_OK;
}

GAIT_API gait_result gait_controller_tick(gait_controller* controller,
                                          const gait_tick_input* input, gait_error* err) {
  Call call("gait_controller_tick", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(require(call, input, "input"));
    return tick_one(call, controller, *input);
  });
}

GAIT_API gait_result gait_controller_tick_batch(gait_controller* const* controllers,
                                                const gait_tick_input* inputs, size_t count,
                                                gait_result* results, gait_error* err) {
  Call call("gait_controller_tick_batch", err);
  return guarded(call, [&]() -> gait_result {
    if (count == 0) return call.ok();
    GAIT_C_TRY(require(call, controllers, "controllers"));
    GAIT_C_TRY(require(call, inputs, "inputs"));
    // Each entry reports through its own controller's logger; only the
    // first failure goes to err.
    gait_result first = GAIT_RESULT_OK;
    for (size_t i = 0; i < count; ++i) {
      gait_controller* c = controllers[i];
      gait_result r;
      if (!c) {
        call.logger = nullptr;
        std::string detail = "[";
        detail += std::to_string(i);
        detail += "]: controller is NULL";
        r = call.fail(GAIT_RESULT_INVALID_ARGUMENT, detail);
      } else {
        call.logger = &c->logger;
        r = tick_one(call, c, inputs[i], static_cast<int64_t>(i));
      }
      if (results) results[i] = r;
      if (r != GAIT_RESULT_OK && first == GAIT_RESULT_OK) {
        first = r;
        call.err = nullptr;  // keep the first failure's message
      }
    }
    return first;
  });
}

GAIT_API gait_result gait_controller_get_local_pose(const gait_controller* controller,
                                                    gait_transform* out, int32_t capacity,
                                                    int32_t* out_count, gait_error* err) {
  Call call("gait_controller_get_local_pose", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(buffer_args(call, out, capacity, out_count));
    const auto pose = controller->controller->local_pose();
    GAIT_C_TRY(fit(call, capacity, static_cast<int32_t>(pose.size()), out_count, "local pose"));
    for (size_t i = 0; i < pose.size(); ++i) to_c(pose[i], &out[i]);
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_get_model_pose(const gait_controller* controller,
                                                    gait_mat4* out, int32_t capacity,
                                                    int32_t* out_count, gait_error* err) {
  Call call("gait_controller_get_model_pose", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(buffer_args(call, out, capacity, out_count));
    const auto pose = controller->controller->model_pose();
    GAIT_C_TRY(fit(call, capacity, static_cast<int32_t>(pose.size()), out_count, "model pose"));
    for (size_t i = 0; i < pose.size(); ++i) {
      const gait::Mat4 m = gait::to_mat4(pose[i]);
      for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row) out[i].m[col * 4 + row] = m[col][row];
    }
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_get_root(const gait_controller* controller,
                                              gait_transform* out, gait_error* err) {
  Call call("gait_controller_get_root", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(require(call, out, "out"));
    to_c(controller->controller->root_transform(), out);
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_get_state(const gait_controller* controller,
                                               gait_controller_state* out, gait_error* err) {
  Call call("gait_controller_get_state", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(require(call, out, "out"));
    GAIT_C_TRY(check_struct_size(call, out->struct_size, sizeof(gait_controller_state),
                                 "gait_controller_state"));
    const gait::Controller& c = *controller->controller;
    gait_controller_state s;
    std::memset(&s, 0, sizeof s);
    s.struct_size = sizeof(gait_controller_state);
    switch (c.state()) {
      case gait::LocomotionState::kWalking: s.locomotion = GAIT_LOCOMOTION_WALKING; break;
      case gait::LocomotionState::kStopping: s.locomotion = GAIT_LOCOMOTION_STOPPING; break;
      case gait::LocomotionState::kStanding: s.locomotion = GAIT_LOCOMOTION_STANDING; break;
    }
    s.position = {c.position().x, c.position().y};
    s.path_heading = c.path_heading();
    s.facing = gait::yaw_of(c.root_transform().rotation);
    s.speed = c.speed();
    s.stopping_distance = c.stopping_distance();
    s.cycle_phase = c.cycle_frame();
    const gait::DeformParams& p = c.params();
    s.params = {p.turn, p.stride, p.facing, p.cadence};
    s.quality = c.quality();
    for (int i = 0; i < 2; ++i) {
      const gait::FootState& f = c.foot(static_cast<gait::Side>(i));
      s.feet[i].phase = static_cast<gait_foot_phase>(static_cast<int>(f.phase));
      s.feet[i].locked = f.locked ? 1 : 0;
      s.feet[i].contact_part = static_cast<gait_foot_contact>(static_cast<int>(f.contact_part));
      s.feet[i].contact = f.contact;
      to_c(f.lock_position, s.feet[i].lock_position);
      to_c(f.ankle_position, s.feet[i].ankle_position);
      s.feet[i].ik_residual = f.ik_residual;
    }
    s.last_tick_clamped = controller->last_tick.clamped ? 1 : 0;
    s.last_tick_substeps = controller->last_tick.substeps;
    *out = s;
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_get_asset(const gait_controller* controller,
                                               const gait_asset** out, gait_error* err) {
  Call call("gait_controller_get_asset", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(require(call, out, "out"));
    *out = controller->asset;
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_reset(gait_controller* controller, gait_error* err) {
  Call call("gait_controller_reset", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    controller->controller->reset();
    const Status t = controller->controller->teleport(controller->start_position,
                                                      controller->start_heading);
    if (!t.ok()) return call.fail(t);
    controller->last_tick = {};
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_teleport(gait_controller* controller, gait_vec2 position,
                                              float heading, gait_error* err) {
  Call call("gait_controller_teleport", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    const Status t = controller->controller->teleport(Vec2(position.x, position.z), heading);
    if (!t.ok()) return call.fail(t);
    return call.ok();
  });
}

// ==== path follower ===========================================================

GAIT_API gait_result gait_path_follower_create(const gait_path_follower_desc* desc,
                                               gait_path_follower** out, gait_error* err) {
  Call call("gait_path_follower_create", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, desc, "desc"));
    GAIT_C_TRY(require(call, out, "out"));
    GAIT_C_TRY(check_struct_size(call, desc->struct_size, sizeof(gait_path_follower_desc),
                                 "gait_path_follower_desc"));
    GAIT_C_TRY(check_allocator(call, desc->allocator, "gait_path_follower_desc.allocator"));
    call.logger = &desc->logger;
    gait::PathFollowerSettings s;
    struct Field {
      float value;
      float* target;
      const char* name;
    } fields[] = {{desc->speed, &s.speed, "speed"},
                  {desc->lookahead, &s.lookahead, "lookahead"},
                  {desc->slow_radius, &s.slow_radius, "slow_radius"},
                  {desc->min_speed, &s.min_speed, "min_speed"},
                  {desc->arrive_radius, &s.arrive_radius, "arrive_radius"},
                  {desc->corner_slowdown, &s.corner_slowdown, "corner_slowdown"}};
    for (const Field& f : fields) {
      if (f.value == 0.0f) continue;
      if (!finite(f.value) || f.value < 0.0f)
        return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                         std::string("gait_path_follower_desc.") + f.name +
                             " must be finite and > 0 (0 = the default), got " + num(f.value));
      *f.target = f.value;
    }
    if (s.corner_slowdown > 1.0f)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_path_follower_desc.corner_slowdown must be in (0, 1], got " +
                           num(s.corner_slowdown));
    if (desc->fixed_facing) {
      if (!finite(desc->facing))
        return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                         "gait_path_follower_desc.facing must be finite, got " + num(desc->facing));
      s.facing = desc->facing;
    }
    gait_path_follower* f = make_with<gait_path_follower>(desc->allocator);
    if (!f) return call.fail(GAIT_RESULT_OUT_OF_MEMORY, "the allocator returned NULL");
    f->allocator = desc->allocator;
    f->memory.hooks = desc->allocator;
    f->logger = desc->logger;
    f->follower.set_settings(s);
    *out = f;
    return call.ok();
  });
}

GAIT_API gait_result gait_path_follower_destroy(gait_path_follower* follower) {
  if (follower) destroy_with(follower);
  return GAIT_RESULT_OK;
}

GAIT_API gait_result gait_path_follower_set_path(gait_path_follower* follower, gait_vec2 from,
                                                 const gait_vec2* waypoints, int32_t count,
                                                 gait_error* err) {
  Call call("gait_path_follower_set_path", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, follower, "follower"));
    call.logger = &follower->logger;
    if (count < 1)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "give at least one waypoint, got count " + std::to_string(count));
    GAIT_C_TRY(require(call, waypoints, "waypoints"));
    std::pmr::vector<Vec2> pts(static_cast<size_t>(count), &follower->memory);
    for (int32_t i = 0; i < count; ++i) pts[static_cast<size_t>(i)] = Vec2(waypoints[i].x, waypoints[i].z);
    const Status s = follower->follower.set_path(Vec2(from.x, from.z), pts);
    if (!s.ok()) return call.fail(s);
    return call.ok();
  });
}

GAIT_API gait_result gait_path_follower_set_target(gait_path_follower* follower, gait_vec2 from,
                                                   gait_vec2 target, gait_error* err) {
  Call call("gait_path_follower_set_target", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, follower, "follower"));
    call.logger = &follower->logger;
    const Status s =
        follower->follower.set_target(Vec2(from.x, from.z), Vec2(target.x, target.z));
    if (!s.ok()) return call.fail(s);
    return call.ok();
  });
}

}  // extern "C"

namespace {

gait_follow_command to_c(const gait::FollowCommand& cmd) {
  return {{cmd.velocity.x, cmd.velocity.y}, cmd.heading, cmd.arrived ? 1 : 0, cmd.remaining};
}

}  // namespace

extern "C" {

GAIT_API gait_result gait_path_follower_update(gait_path_follower* follower,
                                               gait_controller* controller,
                                               gait_follow_command* out, gait_error* err) {
  Call call("gait_path_follower_update", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, follower, "follower"));
    call.logger = &follower->logger;
    GAIT_C_TRY(require(call, controller, "controller"));
    GAIT_C_TRY(require(call, out, "out"));
    *out = to_c(follower->follower.command_for(*controller->controller));
    return call.ok();
  });
}

GAIT_API gait_result gait_path_follower_step(gait_path_follower* follower,
                                             gait_controller* controller, float dt,
                                             gait_follow_command* out, gait_error* err) {
  Call call("gait_path_follower_step", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, follower, "follower"));
    call.logger = &follower->logger;
    GAIT_C_TRY(require(call, controller, "controller"));
    if (!finite(dt) || dt < 0.0f)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT, "dt must be finite and >= 0, got " + num(dt));
    call.logger = &controller->logger;
    const gait::FollowCommand cmd = follower->follower.command_for(*controller->controller);
    GAIT_C_TRY(tick_one(call, controller, {dt, {cmd.velocity.x, cmd.velocity.y}, cmd.heading}));
    if (out) *out = to_c(cmd);
    return call.ok();
  });
}

}  // extern "C"

// ==== engine integration: root motion, events, state, memory, batches ========

namespace {

gait_result from_status(const Call& call, const Status& s) {
  if (s.ok()) return GAIT_RESULT_OK;
  return call.fail(s);
}

}  // namespace

extern "C" {

GAIT_API gait_result gait_controller_get_root_delta(const gait_controller* controller,
                                                    gait_root_delta* out, gait_error* err) {
  Call call("gait_controller_get_root_delta", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(require(call, out, "out"));
    const gait::RootDelta d = controller->controller->root_delta();
    out->translation = {d.translation.x, d.translation.y};
    out->yaw = d.yaw;
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_set_turn_side(gait_controller* controller, int32_t side,
                                                   gait_error* err) {
  Call call("gait_controller_set_turn_side", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    const int32_t v = side;
    if (v != GAIT_TURN_SIDE_SHORTER && v != GAIT_TURN_SIDE_LEFT && v != GAIT_TURN_SIDE_RIGHT)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "side is not a gait_turn_side (0 shorter, 1 left, 2 right): " +
                           std::to_string(v));
    controller->controller->set_turn_side(static_cast<gait::TurnSide>(v));
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_get_steering(const gait_controller* controller,
                                                  gait_steering_report* out, gait_error* err) {
  Call call("gait_controller_get_steering", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(require(call, out, "out"));
    GAIT_C_TRY(check_struct_size(call, out->struct_size, sizeof(gait_steering_report),
                                 "gait_steering_report"));
    const gait::SteeringReport& r = controller->last_tick.steering;
    gait_steering_report o;
    std::memset(&o, 0, sizeof o);
    o.struct_size = sizeof(gait_steering_report);
    o.asked_speed = r.asked_speed;
    o.asked_turn_rate = r.asked_turn_rate;
    o.asked_heading = r.asked_heading;
    o.given_speed = r.given_speed;
    o.given_turn_rate = r.given_turn_rate;
    o.given_heading = r.given_heading;
    o.speed_clamped = r.speed_clamped ? 1 : 0;
    o.turn_rate_clamped = r.turn_rate_clamped ? 1 : 0;
    o.heading_clamped = r.heading_clamped ? 1 : 0;
    *out = o;
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_set_position(gait_controller* controller, gait_vec2 position,
                                                  gait_error* err) {
  Call call("gait_controller_set_position", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(from_status(call, controller->controller->set_position(Vec2(position.x, position.z))));
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_get_events(const gait_controller* controller,
                                                gait_foot_event* out, int32_t capacity,
                                                int32_t* out_count, gait_error* err) {
  Call call("gait_controller_get_events", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(buffer_args(call, out, capacity, out_count));
    const auto events = controller->controller->events();
    GAIT_C_TRY(fit(call, capacity, static_cast<int32_t>(events.size()), out_count, "events"));
    for (size_t i = 0; i < events.size(); ++i) {
      const gait::FootEvent& e = events[i];
      gait_foot_event& o = out[i];
      o.side = e.side == gait::Side::kLeft ? GAIT_SIDE_LEFT : GAIT_SIDE_RIGHT;
      o.type = e.type == gait::FootEventType::kPlant ? GAIT_FOOT_EVENT_PLANT : GAIT_FOOT_EVENT_LIFT;
      o.time = e.time;
      to_c(e.position, o.position);
      o.speed = e.speed;
      o.phase = static_cast<gait_foot_phase>(static_cast<int>(e.phase));
      o.cycle_phase = e.cycle_frame;
    }
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_save_state(const gait_controller* controller, void* out,
                                                size_t capacity, size_t* out_size,
                                                gait_error* err) {
  Call call("gait_controller_save_state", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(require(call, out_size, "out_size"));
    if (capacity > 0 && !out)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "out is NULL but capacity is " + std::to_string(capacity));
    const size_t need = controller->controller->state_size();
    *out_size = need;
    if (capacity < need)
      return call.fail(GAIT_RESULT_BUFFER_TOO_SMALL,
                       "state: capacity " + std::to_string(capacity) + " < " + std::to_string(need) +
                           " bytes needed",
                       /*quiet=*/true);
    size_t size = 0;
    GAIT_C_TRY(from_status(call, controller->controller->save_state(
                                     std::span(static_cast<uint8_t*>(out), capacity), &size)));
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_load_state(gait_controller* controller, const void* data,
                                                size_t size, gait_error* err) {
  Call call("gait_controller_load_state", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(require(call, data, "data"));
    GAIT_C_TRY(from_status(call, controller->controller->load_state(
                                     std::span(static_cast<const uint8_t*>(data), size))));
    controller->last_tick = {};
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_clone(const gait_controller* source,
                                           const gait_allocator* allocator,
                                           gait_controller** out, gait_error* err) {
  Call call("gait_controller_clone", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, source, "source"));
    call.logger = &source->logger;
    GAIT_C_TRY(require(call, out, "out"));
    gait_allocator hooks = source->allocator;
    if (allocator) {
      GAIT_C_TRY(check_allocator(call, *allocator, "allocator"));
      if (allocator->alloc) hooks = *allocator;
    }
    gait_controller* c = make_with<gait_controller>(hooks);
    if (!c) return call.fail(GAIT_RESULT_OUT_OF_MEMORY, "the allocator returned NULL");
    c->allocator = hooks;
    c->logger = source->logger;
    c->memory.hooks = hooks;
    c->start_position = source->start_position;
    c->start_heading = source->start_heading;
    c->last_tick = source->last_tick;
    Result<std::unique_ptr<gait::Controller>> made = [&] {
      try {
        return source->controller->clone(&c->memory);
      } catch (...) {
        destroy_with(c);
        throw;
      }
    }();
    if (!made.ok()) {
      destroy_with(c);
      return call.fail(made.status());
    }
    c->controller = std::move(made).value();
    source->asset->refs.fetch_add(1, std::memory_order_relaxed);
    c->asset = source->asset;
    *out = c;
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_set_lod(gait_controller* controller, const gait_lod* lod,
                                             gait_error* err) {
  Call call("gait_controller_set_lod", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(require(call, lod, "lod"));
    GAIT_C_TRY(check_struct_size(call, lod->struct_size, sizeof(gait_lod), "gait_lod"));
    if (lod->skip_leg_repair != 0 && lod->skip_leg_repair != 1)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_lod.skip_leg_repair must be 0 or 1, got " +
                           std::to_string(lod->skip_leg_repair));
    if (!finite(lod->tick_interval) || lod->tick_interval < 0.0f || lod->tick_interval > 1.0f)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_lod.tick_interval must be in [0, 1] s, got " + num(lod->tick_interval));
    gait::ControllerLod l;
    l.skip_leg_repair = lod->skip_leg_repair == 1;
    l.tick_interval = lod->tick_interval;
    GAIT_C_TRY(from_status(call, controller->controller->set_lod(l)));
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_get_memory_size(const gait_controller* controller,
                                                     size_t* out, gait_error* err) {
  Call call("gait_controller_get_memory_size", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, controller, "controller"));
    call.logger = &controller->logger;
    GAIT_C_TRY(require(call, out, "out"));
    *out = sizeof(gait_controller) + controller->controller->memory_size();
    return call.ok();
  });
}

GAIT_API gait_result gait_asset_get_memory_size(const gait_asset* asset, size_t* out,
                                                gait_error* err) {
  Call call("gait_asset_get_memory_size", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, asset, "asset"));
    call.logger = &asset->logger;
    GAIT_C_TRY(require(call, out, "out"));
    *out = sizeof(gait_asset) + asset->index->memory_size() + asset->index->asset().memory_size();
    return call.ok();
  });
}

GAIT_API gait_result gait_controller_tick_batch_parallel(gait_controller* const* controllers,
                                                         const gait_tick_input* inputs,
                                                         size_t count, gait_result* results,
                                                         const gait_batch_desc* desc,
                                                         gait_error* err) {
  Call call("gait_controller_tick_batch_parallel", err);
  return guarded(call, [&]() -> gait_result {
    gait_batch_desc d;
    std::memset(&d, 0, sizeof d);
    if (desc) {
      GAIT_C_TRY(check_struct_size(call, desc->struct_size, sizeof(gait_batch_desc),
                                   "gait_batch_desc"));
      d = *desc;
    }
    if (d.threads < 0 || d.threads > 64)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_batch_desc.threads must be 0..64, got " + std::to_string(d.threads));
    if (d.job_size < 0)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_batch_desc.job_size must be >= 0, got " + std::to_string(d.job_size));
    if (count == 0) return call.ok();
    GAIT_C_TRY(require(call, controllers, "controllers"));
    GAIT_C_TRY(require(call, inputs, "inputs"));
    // Check the entries first (on this thread, with their messages), so
    // that the workers only tick what is valid.
    gait_result first = GAIT_RESULT_OK;
    auto bad = [&](size_t i) -> bool {
      const gait_controller* c = controllers[i];
      const gait_tick_input& in = inputs[i];
      return !c || !finite(in.dt) || in.dt < 0.0f || !finite(in.velocity.x) ||
             !finite(in.velocity.z) || !finite(in.heading);
    };
    for (size_t i = 0; i < count; ++i) {
      if (!bad(i)) {
        if (results) results[i] = GAIT_RESULT_OK;
        continue;
      }
      gait_result r;
      if (!controllers[i]) {
        call.logger = nullptr;
        r = call.fail(GAIT_RESULT_INVALID_ARGUMENT, "[" + std::to_string(i) + "]: controller is NULL");
      } else {
        call.logger = &controllers[i]->logger;
        r = tick_one(call, controllers[i], inputs[i], static_cast<int64_t>(i));  // fails, changes nothing
      }
      if (results) results[i] = r;
      if (first == GAIT_RESULT_OK) {
        first = r;
        call.err = nullptr;  // keep the first failure's message
      }
    }
    // The valid entries, split over the workers. The C++ batch takes the
    // controllers' C++ objects and skips the invalid entries (null).
    const size_t job_size = d.job_size > 0 ? static_cast<size_t>(d.job_size) : 64;
    auto tick_range = [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        if (bad(i)) continue;
        gait_controller* c = controllers[i];
        gait::TickReport report;
        const Status s = c->controller->tick(inputs[i].dt, Vec2(inputs[i].velocity.x, inputs[i].velocity.z),
                                             inputs[i].heading, &report);
        c->last_tick = report;
        if (report.clamped && c->logger.func) {
          char text[160];
          std::snprintf(text, sizeof text, "gait_controller_tick_batch_parallel: [%zu]: dt %g s was clamped to max_tick",
                        i, static_cast<double>(inputs[i].dt));
          c->logger.func(GAIT_LOG_LEVEL_WARNING, text, c->logger.user_data);
        }
        (void)s;  // valid inputs: cannot fail
      }
    };
    const size_t jobs = (count + job_size - 1) / job_size;
    struct Ctx {
      decltype(tick_range)* run;
      size_t job_size, count;
    } ctx{&tick_range, job_size, count};
    auto job = [](void* data, int32_t j) {
      Ctx* x = static_cast<Ctx*>(data);
      const size_t b = static_cast<size_t>(j) * x->job_size;
      (*x->run)(b, std::min(b + x->job_size, x->count));
    };
    if (d.jobs.run) {
      d.jobs.run(static_cast<int32_t>(jobs), job, &ctx, d.jobs.user_data);
    } else if (d.threads <= 1 || jobs <= 1) {
      tick_range(0, count);
    } else {
      std::atomic<size_t> next{0};
      auto work = [&]() {
        for (size_t j = next.fetch_add(1); j < jobs; j = next.fetch_add(1)) job(&ctx, static_cast<int32_t>(j));
      };
      const size_t extra = std::min(static_cast<size_t>(d.threads), jobs) - 1;
      std::vector<std::thread> pool;
      pool.reserve(extra);
      try {
        for (size_t t = 0; t < extra; ++t) pool.emplace_back(work);
      } catch (...) {
        // No more threads: the ones started and this one do the work.
      }
      work();
      for (std::thread& t : pool) t.join();
    }
    return first;
  });
}

GAIT_API gait_result gait_thread_pool_create(const gait_thread_pool_desc* desc,
                                             gait_thread_pool** out, gait_error* err) {
  Call call("gait_thread_pool_create", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, desc, "desc"));
    GAIT_C_TRY(require(call, out, "out"));
    GAIT_C_TRY(check_struct_size(call, desc->struct_size, sizeof(gait_thread_pool_desc),
                                 "gait_thread_pool_desc"));
    GAIT_C_TRY(check_allocator(call, desc->allocator, "gait_thread_pool_desc.allocator"));
    call.logger = &desc->logger;
    if (desc->threads < 1 || desc->threads > 64)
      return call.fail(GAIT_RESULT_INVALID_ARGUMENT,
                       "gait_thread_pool_desc.threads must be 1..64, got " +
                           std::to_string(desc->threads));
    Result<std::unique_ptr<gait::ThreadPool>> pool = gait::ThreadPool::create(desc->threads);
    if (!pool.ok()) return call.fail(pool.status());
    gait_thread_pool* p = make_with<gait_thread_pool>(desc->allocator);
    if (!p) return call.fail(GAIT_RESULT_OUT_OF_MEMORY, "the allocator returned NULL");
    p->allocator = desc->allocator;
    p->logger = desc->logger;
    p->pool = std::move(pool).value();
    *out = p;
    return call.ok();
  });
}

GAIT_API gait_result gait_thread_pool_destroy(gait_thread_pool* pool) {
  if (pool) destroy_with(pool);
  return GAIT_RESULT_OK;
}

GAIT_API gait_result gait_thread_pool_get_job_system(gait_thread_pool* pool,
                                                     gait_job_system* out, gait_error* err) {
  Call call("gait_thread_pool_get_job_system", err);
  return guarded(call, [&]() -> gait_result {
    GAIT_C_TRY(require(call, pool, "pool"));
    call.logger = &pool->logger;
    GAIT_C_TRY(require(call, out, "out"));
    out->run = [](int32_t job_count, gait_job_func job, void* job_data, void* user_data) {
      static_cast<gait::ThreadPool*>(user_data)->run(job_count, job, job_data);
    };
    out->user_data = pool->pool.get();
    return call.ok();
  });
}

}  // extern "C"
