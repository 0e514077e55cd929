#include "gait/offline/asset_writer.h"

#include <cstring>
#include <string>

#include "gait/offline/output_file.h"
#include "gait/runtime/asset_file.h"

namespace gait {
namespace {

// Little-endian, fixed-width output (layout: gait/runtime/asset_file.h).
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>* out) : out_(out) {}

  void u8(uint8_t v) { out_->push_back(v); }
  void u32(uint32_t v) {
    for (int k = 0; k < 4; ++k) out_->push_back(static_cast<uint8_t>(v >> (8 * k)));
  }
  void u64(uint64_t v) {
    for (int k = 0; k < 8; ++k) out_->push_back(static_cast<uint8_t>(v >> (8 * k)));
  }
  void i32(int32_t v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    u32(u);
  }
  // By bit pattern, so the round trip is exact (-0, denormals, payload bits).
  void f32(float v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    u32(u);
  }
  void transform(const Transform& t) {
    const float v[10] = {t.translation.x, t.translation.y, t.translation.z,
                         t.rotation.x,    t.rotation.y,    t.rotation.z,
                         t.rotation.w,    t.scale.x,       t.scale.y,
                         t.scale.z};
    for (float x : v) f32(x);
  }

 private:
  std::vector<uint8_t>* out_;
};

void put_u64_at(std::vector<uint8_t>& bytes, size_t at, uint64_t v) {
  for (int k = 0; k < 8; ++k) bytes[at + k] = static_cast<uint8_t>(v >> (8 * k));
}

void write_samples(std::span<const QualitySample> samples, ByteWriter& w);

void write_payload(const MotionAsset& asset, ByteWriter& w) {
  const Cycle& c = asset.cycle();
  const Skeleton& sk = c.skeleton;
  const int j = c.joint_count();

  w.u32(static_cast<uint32_t>(j));
  for (const std::string& name : sk.names) {
    w.u32(static_cast<uint32_t>(name.size()));
    for (char ch : name) w.u8(static_cast<uint8_t>(ch));
  }
  for (int p : sk.parents) w.i32(p);
  for (const Transform& t : sk.rest) w.transform(t);

  w.i32(c.legs.hips);
  for (const LegJoints& l : c.legs.legs) {
    w.i32(l.upper);
    w.i32(l.lower);
    w.i32(l.foot);
    w.i32(l.toe);
  }

  w.f32(c.fps);
  w.u32(static_cast<uint32_t>(c.frame_count));
  for (const Transform& t : c.locals) w.transform(t);
  for (const RootFrame& r : c.root) {
    w.f32(r.x);
    w.f32(r.z);
    w.f32(r.yaw);
  }
  for (const auto& side : c.phases)
    for (FootPhase ph : side) w.u8(static_cast<uint8_t>(ph));

  const QualitySettings& s = asset.settings();
  for (float v : {s.max_ik_error, s.max_planted_drift, s.soft_ik_start, s.max_joint_jump,
                  s.thigh_radius, s.shin_radius, s.foot_radius, s.collision_tolerance,
                  s.max_pelvis_drop, s.max_timing_ratio})
    w.f32(v);

  const ParamBox& box = asset.box();
  for (const ParamAxis* a : {&box.turn, &box.stride, &box.facing, &box.cadence}) {
    w.f32(a->min);
    w.f32(a->max);
    w.i32(a->count);
  }
  w.i32(box.refine_levels);

  write_samples(asset.samples(), w);
  // Version 3: the backward walk's samples (an asset without one is
  // written as version 2).
  if (!asset.backward_samples().empty()) write_samples(asset.backward_samples(), w);
}

void write_samples(std::span<const QualitySample> samples, ByteWriter& w) {
  w.u32(static_cast<uint32_t>(samples.size()));
  for (const QualitySample& q : samples) {
    w.f32(q.params.turn);
    w.f32(q.params.stride);
    w.f32(q.params.facing);
    w.f32(q.params.cadence);
    w.f32(q.outcome.speed_along);
    w.f32(q.outcome.speed_across);
    w.f32(q.outcome.turn_rate);
    w.f32(q.outcome.facing_offset);
    w.f32(q.quality);
    w.u8(static_cast<uint8_t>(q.reason));
    w.f32(q.ik_error);
    w.f32(q.planted_drift);
    w.f32(q.joint_jump);
    w.f32(q.min_separation);
    for (float v : {q.terms.reach, q.terms.continuity, q.terms.clearance, q.terms.timing,
                    q.ik_margin, q.joint_speed_ratio, q.swing_speed_ratio})
      w.f32(v);
  }
}

}  // namespace

std::vector<uint8_t> serialize_motion_asset(const MotionAsset& asset) {
  std::vector<uint8_t> bytes;
  ByteWriter w(&bytes);
  for (char ch : kAssetTag) w.u8(static_cast<uint8_t>(ch));
  w.u32(asset.backward_samples().empty() ? 2u : kAssetVersion);
  w.u32(0);  // flags
  w.u64(0);  // payload size, patched below
  w.u64(0);  // content hash, patched below
  write_payload(asset, w);
  const uint64_t payload_size = bytes.size() - kAssetHeaderSize;
  put_u64_at(bytes, kAssetPayloadSizeOffset, payload_size);
  put_u64_at(bytes, kAssetHashOffset,
             asset_content_hash(std::span<const uint8_t>(bytes).subspan(kAssetHeaderSize)));
  return bytes;
}

Result<std::vector<uint8_t>> encode_motion_asset(const MotionAsset& asset,
                                                 const std::string& name) {
  std::vector<uint8_t> bytes = serialize_motion_asset(asset);
  // MotionAsset::create does not check everything the loader does (finite
  // locals and sample measures, name lengths); refuse to write a file that
  // would not load rather than find out at run time.
  Result<std::shared_ptr<const MotionAsset>> check = read_motion_asset(bytes, name);
  if (!check.ok())
    return Status{StatusCode::kInvalidArgument,
                  "cannot write " + name + ": the asset would not load back: " +
                      check.status().message()};
  return bytes;
}

Status write_motion_asset(const MotionAsset& asset, const std::string& path) {
  Result<std::vector<uint8_t>> bytes = encode_motion_asset(asset, path);
  if (!bytes.ok()) return bytes.status();
  return write_file_replacing(path, *bytes);
}

}  // namespace gait
