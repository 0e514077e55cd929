#include "gait/runtime/asset_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace gait {
namespace {

// Smallest encodings, used to bound every count by the bytes left before
// anything is allocated (a lying count must not allocate gigabytes).
constexpr uint64_t kTransformBytes = 10 * 4;
constexpr uint64_t kRootFrameBytes = 3 * 4;
constexpr uint64_t kMinJointBytes = 4 + 1 + 4 + kTransformBytes;  // name len, 1 char, parent, rest
constexpr uint64_t kSampleBytes = 4 * 4 + 4 * 4 + 4 + 1 + 4 * 4 + 4 * 4 + 3 * 4;  // 81

uint32_t load_u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

uint64_t load_u64(const uint8_t* p) {
  return static_cast<uint64_t>(load_u32(p)) | static_cast<uint64_t>(load_u32(p + 4)) << 32;
}

std::string hex64(uint64_t v) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// The tag as text, with unprintable bytes escaped, for "not a Gait asset".
std::string quote_bytes(std::span<const uint8_t> bytes) {
  std::string s = "'";
  for (uint8_t b : bytes) {
    if (b >= 0x20 && b < 0x7f && b != '\'' && b != '\\') {
      s += static_cast<char>(b);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02x", b);
      s += buf;
    }
  }
  return s + "'";
}

Status corrupt(const std::string& source, uint64_t at, const std::string& what) {
  return {StatusCode::kCorrupt, source + ": byte " + std::to_string(at) + ": " + what};
}

// Checks the header against the total size of the file (which may be larger
// than `head`, when the loader has read only the header so far). Returns the
// payload size.
Result<uint64_t> check_header(std::span<const uint8_t> head, uint64_t file_size,
                              const std::string& source) {
  const size_t tag_bytes = std::min<size_t>(head.size(), sizeof kAssetTag);
  // A file shorter than the tag that agrees with it so far is truncated.
  if (tag_bytes > 0 && std::memcmp(head.data(), kAssetTag, tag_bytes) != 0)
    return corrupt(source, 0,
                   "not a Gait asset (tag " + quote_bytes(head.first(tag_bytes)) +
                       ", expected 'GAIT')");
  if (head.size() < kAssetHeaderSize)
    return corrupt(source, head.size(),
                   "truncated: file has " + std::to_string(file_size) +
                       " bytes, a Gait header needs " + std::to_string(kAssetHeaderSize));
  const uint32_t version = load_u32(head.data() + kAssetVersionOffset);
  if (version == 0)
    return corrupt(source, kAssetVersionOffset,
                   "asset version 0 is invalid (versions start at 1)");
  if (version > kAssetVersion)
    return Status{StatusCode::kUnsupported,
                  source + ": byte " + std::to_string(kAssetVersionOffset) +
                      ": asset version " + std::to_string(version) +
                      " is newer than this Gait (" + std::to_string(kAssetVersion) +
                      "); rebake the asset or update Gait"};
  if (version == 1)
    return Status{StatusCode::kUnsupported,
                  source + ": byte " + std::to_string(kAssetVersionOffset) +
                      ": asset version " + std::to_string(version) +
                      " holds the ungraded quality of an older Gait (no quality terms; a "
                      "minimum quality would select other samples than it says); rebake it "
                      "with this Gait (version " +
                      std::to_string(kAssetVersion) + ")"};
  if (version < kOldestAssetVersion)
    return Status{StatusCode::kUnsupported,
                  source + ": byte " + std::to_string(kAssetVersionOffset) +
                      ": asset version " + std::to_string(version) +
                      " is older than this Gait reads; rebake it with this Gait (version " +
                      std::to_string(kAssetVersion) + ")"};
  const uint32_t flags = load_u32(head.data() + kAssetFlagsOffset);
  if (flags != 0)
    return corrupt(source, kAssetFlagsOffset,
                   "flags " + hex64(flags) + " are not defined in version " +
                       std::to_string(version) + " (expected 0)");
  const uint64_t payload_size = load_u64(head.data() + kAssetPayloadSizeOffset);
  const uint64_t have = file_size - kAssetHeaderSize;
  if (payload_size > have)
    return corrupt(source, kAssetPayloadSizeOffset,
                   "truncated: header says " + std::to_string(payload_size) +
                       " bytes of payload, file has " + std::to_string(have));
  if (payload_size < have)
    return corrupt(source, kAssetHeaderSize + payload_size,
                   "trailing garbage: header says " + std::to_string(payload_size) +
                       " bytes of payload, file has " + std::to_string(have) + " (" +
                       std::to_string(have - payload_size) + " extra bytes)");
  return payload_size;
}

// Bounds-checked little-endian reads of the payload. Labels are callables so
// that the message text is built only when something fails.
class PayloadReader {
 public:
  PayloadReader(std::span<const uint8_t> file, const std::string& source)
      : file_(file), pos_(kAssetHeaderSize), source_(source) {}

  uint64_t pos() const { return pos_; }
  uint64_t left() const { return file_.size() - pos_; }
  Status error(uint64_t at, const std::string& what) const {
    return corrupt(source_, at, what);
  }

  template <class Label>
  Status need(uint64_t n, Label&& label) const {
    if (left() >= n) return Status::Ok();
    return error(pos_, "payload ends inside " + label() + " (needs " + std::to_string(n) +
                           " bytes, " + std::to_string(left()) + " left)");
  }

  template <class Label>
  Status u8(uint8_t* out, Label&& label) {
    GAIT_RETURN_IF_ERROR(need(1, label));
    *out = file_[pos_++];
    return Status::Ok();
  }

  template <class Label>
  Status u32(uint32_t* out, Label&& label) {
    GAIT_RETURN_IF_ERROR(need(4, label));
    *out = load_u32(file_.data() + pos_);
    pos_ += 4;
    return Status::Ok();
  }

  template <class Label>
  Status i32(int32_t* out, Label&& label) {
    uint32_t u = 0;
    GAIT_RETURN_IF_ERROR(u32(&u, label));
    std::memcpy(out, &u, 4);  // two's complement, as written
    return Status::Ok();
  }

  template <class Label>
  Status f32(float* out, Label&& label) {
    const uint64_t at = pos_;
    uint32_t bits = 0;
    GAIT_RETURN_IF_ERROR(u32(&bits, label));
    std::memcpy(out, &bits, 4);
    if (!std::isfinite(*out))
      return error(at, label() + " is not finite (" + std::to_string(*out) + ", bits " +
                           hex64(bits) + ")");
    return Status::Ok();
  }

  // A count whose elements take at least `min_bytes_each` bytes that follow
  // it (plus `fixed_bytes` more that always follow): refused when the rest of
  // the payload cannot hold them, before anyone allocates for them.
  template <class Label>
  Status count(uint32_t* out, uint64_t min_bytes_each, uint64_t fixed_bytes, Label&& label) {
    const uint64_t at = pos_;
    GAIT_RETURN_IF_ERROR(u32(out, label));
    const uint64_t rest = left() >= fixed_bytes ? left() - fixed_bytes : 0;
    if (*out > static_cast<uint32_t>(std::numeric_limits<int32_t>::max()) ||
        (min_bytes_each > 0 && *out > rest / min_bytes_each))
      return error(at, label() + " " + std::to_string(*out) + " is more than the " +
                           std::to_string(left()) + " bytes left can hold (" +
                           std::to_string(min_bytes_each) + " bytes each at least)");
    return Status::Ok();
  }

  template <class Label>
  Status transform(Transform* t, Label&& label) {
    static constexpr const char* kComponent[10] = {
        "translation.x", "translation.y", "translation.z", "rotation.x", "rotation.y",
        "rotation.z",    "rotation.w",    "scale.x",       "scale.y",    "scale.z"};
    float v[10];
    for (int k = 0; k < 10; ++k)
      GAIT_RETURN_IF_ERROR(f32(&v[k], [&] { return label() + " " + kComponent[k]; }));
    t->translation = Vec3(v[0], v[1], v[2]);
    t->rotation = Quat(v[6], v[3], v[4], v[5]);  // glm::quat is (w, x, y, z)
    t->scale = Vec3(v[7], v[8], v[9]);
    return Status::Ok();
  }

 private:
  std::span<const uint8_t> file_;
  uint64_t pos_;
  const std::string& source_;
};

std::string str(const char* s) { return s; }

Status read_skeleton(PayloadReader& r, Skeleton* sk) {
  uint32_t j = 0;
  // After the skeleton come at least the leg map, fps and frame count.
  GAIT_RETURN_IF_ERROR(r.count(&j, kMinJointBytes, 0, [] { return str("joint count"); }));
  if (j == 0) return r.error(r.pos() - 4, "joint count is 0; a skeleton needs joints");
  sk->names.resize(j);
  sk->parents.resize(j);
  sk->rest.resize(j);
  for (uint32_t i = 0; i < j; ++i) {
    auto label = [i] { return "joint " + std::to_string(i) + " name length"; };
    const uint64_t at = r.pos();
    uint32_t len = 0;
    GAIT_RETURN_IF_ERROR(r.u32(&len, label));
    if (len == 0) return r.error(at, "joint " + std::to_string(i) + " name is empty");
    if (len > kMaxJointNameBytes)
      return r.error(at, "joint " + std::to_string(i) + " name length " + std::to_string(len) +
                             " is longer than " + std::to_string(kMaxJointNameBytes));
    GAIT_RETURN_IF_ERROR(r.need(len, [i] { return "joint " + std::to_string(i) + " name"; }));
    std::string& name = sk->names[i];
    name.resize(len);
    for (uint32_t k = 0; k < len; ++k) {
      uint8_t c = 0;
      GAIT_RETURN_IF_ERROR(r.u8(&c, [] { return str("joint name"); }));
      if (c == 0)
        return r.error(r.pos() - 1, "joint " + std::to_string(i) + " name contains a NUL byte");
      name[k] = static_cast<char>(c);
    }
  }
  for (uint32_t i = 0; i < j; ++i) {
    const uint64_t at = r.pos();
    int32_t p = 0;
    GAIT_RETURN_IF_ERROR(r.i32(&p, [&] { return "joint '" + sk->names[i] + "' parent"; }));
    if (p != kNoJoint && (p < 0 || static_cast<uint32_t>(p) >= i))
      return r.error(at, "joint '" + sk->names[i] + "' has parent " + std::to_string(p) +
                             "; expected -1 or a joint before it (0.." +
                             std::to_string(static_cast<int64_t>(i) - 1) + ")");
    sk->parents[i] = p;
  }
  for (uint32_t i = 0; i < j; ++i)
    GAIT_RETURN_IF_ERROR(
        r.transform(&sk->rest[i], [&] { return "joint '" + sk->names[i] + "' rest"; }));
  return Status::Ok();
}

Status read_leg_map(PayloadReader& r, int joint_count, LegMap* legs) {
  auto joint = [&](int* out, const std::string& what, bool optional) -> Status {
    const uint64_t at = r.pos();
    int32_t v = 0;
    GAIT_RETURN_IF_ERROR(r.i32(&v, [&] { return "leg map " + what; }));
    if (!(v >= 0 && v < joint_count) && !(optional && v == kNoJoint))
      return r.error(at, "leg map " + what + " is joint " + std::to_string(v) + "; expected " +
                             (optional ? "-1 or " : "") + "0.." +
                             std::to_string(joint_count - 1));
    *out = v;
    return Status::Ok();
  };
  GAIT_RETURN_IF_ERROR(joint(&legs->hips, "hips", false));
  for (int s = 0; s < kSideCount; ++s) {
    const std::string side = side_name(static_cast<Side>(s));
    LegJoints& l = legs->legs[s];
    GAIT_RETURN_IF_ERROR(joint(&l.upper, side + " upper leg", false));
    GAIT_RETURN_IF_ERROR(joint(&l.lower, side + " lower leg", false));
    GAIT_RETURN_IF_ERROR(joint(&l.foot, side + " foot", false));
    GAIT_RETURN_IF_ERROR(joint(&l.toe, side + " toe", true));
  }
  return Status::Ok();
}

Status read_frames(PayloadReader& r, Cycle* c) {
  GAIT_RETURN_IF_ERROR(r.f32(&c->fps, [] { return str("fps"); }));
  const uint64_t j = static_cast<uint64_t>(c->joint_count());
  // Per frame: J locals, one root frame and a phase per foot; one more root
  // frame follows the last.
  uint32_t n = 0;
  GAIT_RETURN_IF_ERROR(r.count(&n, j * kTransformBytes + kRootFrameBytes + kSideCount,
                               kRootFrameBytes, [] { return str("frame count"); }));
  c->frame_count = static_cast<int>(n);
  c->locals.resize(static_cast<size_t>(n) * j);
  for (uint32_t f = 0; f < n; ++f)
    for (uint64_t k = 0; k < j; ++k)
      GAIT_RETURN_IF_ERROR(r.transform(&c->locals[f * j + k], [&] {
        return "frame " + std::to_string(f) + " joint '" + c->skeleton.names[k] + "' local";
      }));
  c->root.resize(static_cast<size_t>(n) + 1);
  for (uint32_t f = 0; f <= n; ++f) {
    RootFrame& rf = c->root[f];
    auto label = [f](const char* what) {
      return [f, what] { return "root frame " + std::to_string(f) + " " + what; };
    };
    GAIT_RETURN_IF_ERROR(r.f32(&rf.x, label("x")));
    GAIT_RETURN_IF_ERROR(r.f32(&rf.z, label("z")));
    GAIT_RETURN_IF_ERROR(r.f32(&rf.yaw, label("yaw")));
  }
  for (int s = 0; s < kSideCount; ++s) {
    c->phases[s].resize(n);
    for (uint32_t f = 0; f < n; ++f) {
      auto label = [&] {
        return std::string(side_name(static_cast<Side>(s))) + " foot phase of frame " +
               std::to_string(f);
      };
      uint8_t v = 0;
      GAIT_RETURN_IF_ERROR(r.u8(&v, label));
      if (v >= kFootPhaseCount)
        return r.error(r.pos() - 1, label() + " is " + std::to_string(v) + "; expected 0.." +
                                        std::to_string(kFootPhaseCount - 1));
      c->phases[s][f] = static_cast<FootPhase>(v);
    }
  }
  return Status::Ok();
}

Status read_settings(PayloadReader& r, QualitySettings* s) {
  struct Field {
    float* value;
    const char* name;
  };
  const Field fields[] = {{&s->max_ik_error, "max_ik_error"},
                          {&s->max_planted_drift, "max_planted_drift"},
                          {&s->soft_ik_start, "soft_ik_start"},
                          {&s->max_joint_jump, "max_joint_jump"},
                          {&s->thigh_radius, "thigh_radius"},
                          {&s->shin_radius, "shin_radius"},
                          {&s->foot_radius, "foot_radius"},
                          {&s->collision_tolerance, "collision_tolerance"},
                          {&s->max_pelvis_drop, "max_pelvis_drop"},
                          {&s->max_timing_ratio, "max_timing_ratio"}};
  for (const Field& f : fields)
    GAIT_RETURN_IF_ERROR(r.f32(f.value, [&] { return std::string("settings ") + f.name; }));
  return Status::Ok();
}

Status read_box(PayloadReader& r, ParamBox* box) {
  struct Axis {
    ParamAxis* axis;
    const char* name;
  };
  const Axis axes[] = {{&box->turn, "turn"},
                       {&box->stride, "stride"},
                       {&box->facing, "facing"},
                       {&box->cadence, "cadence"}};
  for (const Axis& a : axes) {
    GAIT_RETURN_IF_ERROR(
        r.f32(&a.axis->min, [&] { return std::string("box ") + a.name + " min"; }));
    GAIT_RETURN_IF_ERROR(
        r.f32(&a.axis->max, [&] { return std::string("box ") + a.name + " max"; }));
    int32_t count = 0;
    GAIT_RETURN_IF_ERROR(
        r.i32(&count, [&] { return std::string("box ") + a.name + " count"; }));
    a.axis->count = count;  // its range is MotionAsset::create's to check
  }
  int32_t refine = 0;
  GAIT_RETURN_IF_ERROR(r.i32(&refine, [] { return str("box refine_levels"); }));
  box->refine_levels = refine;
  return Status::Ok();
}

// `kind` names the list in messages: "sample" or "backward sample".
Status read_samples(PayloadReader& r, std::vector<QualitySample>* samples,
                    const char* kind = "sample", uint32_t min_count = 0) {
  uint32_t n = 0;
  const uint64_t at = r.pos();
  GAIT_RETURN_IF_ERROR(
      r.count(&n, kSampleBytes, 0, [kind] { return std::string(kind) + " count"; }));
  if (n < min_count)
    return r.error(at, std::string(kind) + " count is " + std::to_string(n) + "; expected at least " +
                           std::to_string(min_count));
  samples->resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    QualitySample& q = (*samples)[i];
    auto label = [i, kind](const char* what) {
      return [i, what, kind] { return std::string(kind) + " " + std::to_string(i) + " " + what; };
    };
    GAIT_RETURN_IF_ERROR(r.f32(&q.params.turn, label("params.turn")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.params.stride, label("params.stride")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.params.facing, label("params.facing")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.params.cadence, label("params.cadence")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.outcome.speed_along, label("outcome.speed_along")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.outcome.speed_across, label("outcome.speed_across")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.outcome.turn_rate, label("outcome.turn_rate")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.outcome.facing_offset, label("outcome.facing_offset")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.quality, label("quality")));
    uint8_t reason = 0;
    GAIT_RETURN_IF_ERROR(r.u8(&reason, label("reason")));
    if (reason >= kDiscardReasonCount)
      return r.error(r.pos() - 1, std::string(kind) + " " + std::to_string(i) + " reason is " +
                                      std::to_string(reason) + "; expected 0.." +
                                      std::to_string(kDiscardReasonCount - 1));
    q.reason = static_cast<DiscardReason>(reason);
    GAIT_RETURN_IF_ERROR(r.f32(&q.ik_error, label("ik_error")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.planted_drift, label("planted_drift")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.joint_jump, label("joint_jump")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.min_separation, label("min_separation")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.terms.reach, label("terms.reach")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.terms.continuity, label("terms.continuity")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.terms.clearance, label("terms.clearance")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.terms.timing, label("terms.timing")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.ik_margin, label("ik_margin")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.joint_speed_ratio, label("joint_speed_ratio")));
    GAIT_RETURN_IF_ERROR(r.f32(&q.swing_speed_ratio, label("swing_speed_ratio")));
  }
  return Status::Ok();
}

}  // namespace

uint64_t asset_content_hash(std::span<const uint8_t> payload) {
  uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64 offset basis
  for (uint8_t b : payload) {
    h ^= b;
    h *= 0x100000001b3ull;  // FNV 64 prime
  }
  return h;
}

Result<std::shared_ptr<const MotionAsset>> read_motion_asset(std::span<const uint8_t> bytes,
                                                             const std::string& source) {
  Result<uint64_t> payload_size =
      check_header(bytes.first(std::min(bytes.size(), kAssetHeaderSize)), bytes.size(), source);
  if (!payload_size.ok()) return payload_size.status();
  const uint64_t stored = load_u64(bytes.data() + kAssetHashOffset);
  const uint64_t actual = asset_content_hash(bytes.subspan(kAssetHeaderSize));
  if (stored != actual)
    return corrupt(source, kAssetHashOffset,
                   "content hash mismatch: header says " + hex64(stored) +
                       ", payload hashes to " + hex64(actual));

  PayloadReader r(bytes, source);
  Cycle cycle;
  QualitySettings settings;
  ParamBox box;
  std::vector<QualitySample> samples, backward;
  const uint32_t version = load_u32(bytes.data() + kAssetVersionOffset);
  GAIT_RETURN_IF_ERROR(read_skeleton(r, &cycle.skeleton));
  GAIT_RETURN_IF_ERROR(read_leg_map(r, cycle.joint_count(), &cycle.legs));
  GAIT_RETURN_IF_ERROR(read_frames(r, &cycle));
  GAIT_RETURN_IF_ERROR(read_settings(r, &settings));
  GAIT_RETURN_IF_ERROR(read_box(r, &box));
  GAIT_RETURN_IF_ERROR(read_samples(r, &samples));
  if (version >= 3)
    GAIT_RETURN_IF_ERROR(read_samples(r, &backward, "backward sample", /*min_count=*/1));
  if (r.left() != 0)
    return r.error(r.pos(), "trailing garbage: " + std::to_string(r.left()) +
                                " bytes inside the payload after the last sample");

  Result<std::shared_ptr<const MotionAsset>> asset =
      MotionAsset::create(std::move(cycle), settings, box, std::move(samples), std::move(backward));
  if (!asset.ok())
    return Status{StatusCode::kCorrupt,
                  source + ": asset content is invalid: " + asset.status().message()};
  return asset;
}

Result<std::shared_ptr<const MotionAsset>> load_motion_asset(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found)
    return Status{StatusCode::kNotFound, path + ": no such file"};
  if (ec) return Status{StatusCode::kIoError, path + ": " + ec.message()};
  if (fs::is_directory(st))
    return Status{StatusCode::kIoError, path + ": is a directory, not an asset file"};

  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    const int err = errno;
    return Status{err == ENOENT ? StatusCode::kNotFound : StatusCode::kIoError,
                  path + ": cannot open: " + std::strerror(err)};
  }
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{f};
  const uintmax_t file_size = fs::file_size(path, ec);
  if (ec) return Status{StatusCode::kIoError, path + ": cannot get its size: " + ec.message()};

  // The header first: a file that is not an asset, or whose size disagrees
  // with its header, is refused before its bulk is read into memory.
  std::vector<uint8_t> bytes(std::min<uintmax_t>(file_size, kAssetHeaderSize));
  if (std::fread(bytes.data(), 1, bytes.size(), f) != bytes.size())
    return Status{StatusCode::kIoError, path + ": read failed in the header"};
  Result<uint64_t> payload_size = check_header(bytes, file_size, path);
  if (!payload_size.ok()) return payload_size.status();

  if (*payload_size > std::numeric_limits<size_t>::max() - kAssetHeaderSize)
    return Status{StatusCode::kUnsupported,
                  path + ": payload of " + std::to_string(*payload_size) +
                      " bytes does not fit in this process's memory"};
  bytes.resize(kAssetHeaderSize + static_cast<size_t>(*payload_size));
  const size_t want = static_cast<size_t>(*payload_size);
  const size_t got = std::fread(bytes.data() + kAssetHeaderSize, 1, want, f);
  if (got != want || std::ferror(f))
    return Status{StatusCode::kIoError, path + ": read " + std::to_string(got) + " of " +
                                            std::to_string(want) +
                                            " payload bytes (did the file change?)"};
  if (std::fgetc(f) != EOF)
    return Status{StatusCode::kIoError, path + ": the file grew while it was read"};
  return read_motion_asset(bytes, path);
}

}  // namespace gait
