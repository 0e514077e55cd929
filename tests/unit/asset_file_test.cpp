// The `.gait` asset file: bit-exact round trip, the documented layout, file
// I/O, every kind of hostile input (truncation, flips, wrong tag, newer
// version, lying counts, bad enums, non-finite floats, trailing bytes), and
// the frozen version-2 file tests/data/asset_v2_small.gait (an asset without
// a backward walk is still written as it), version 3's backward samples, and
// the refusal
// of the frozen version-1 file tests/data/asset_v1_small.gait (whose quality
// is the ungraded one of version 1).
//
// The frozen version-2 file is regenerated only with GAIT_REGENERATE_FROZEN=1,
// and only while the writer writes such an asset as version 2; a format
// change that makes it fail is a format change that breaks assets already
// shipped.
#include "gait/runtime/asset_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "gait/offline/asset_writer.h"
#include "synthetic_cycle.h"
#include "test_support.h"

namespace gait {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

constexpr char kSource[] = "mem.gait";
constexpr int kFrames = 10;
constexpr int kJoints = 9;
constexpr uint64_t kTransformBytes = 40;
constexpr uint64_t kSampleBytes = 81;

// ---------------------------------------------------------------------------
// The synthetic asset. It is also the content of the frozen file, so it is
// built from float literals and single operations only (no libm, no fused
// multiply-add), which give the same bits on every platform. Do not change
// it without adding a new frozen file.

Cycle make_cycle() {
  Cycle c = test::two_leg_cycle(kFrames, 30.0f);
  const Skeleton& sk = c.skeleton;

  // Thigh swing about +X as (w, x) of unit quaternions, and hips height (m).
  static constexpr float kSwingW[kFrames] = {1.0f,        0.99498744f, 0.97979590f,
                                             0.96824584f, 0.97979590f, 0.99498744f,
                                             1.0f,        0.99498744f, 0.97979590f,
                                             0.99498744f};
  static constexpr float kSwingX[kFrames] = {0.0f, 0.1f,  0.2f,  0.25f, 0.2f,
                                             0.1f, 0.0f, -0.1f, -0.2f, -0.1f};
  static constexpr float kHipsY[kFrames] = {0.90f, 0.91f, 0.92f, 0.91f, 0.90f,
                                            0.90f, 0.91f, 0.92f, 0.91f, 0.90f};
  static constexpr float kYaw[kFrames + 1] = {0.0f,   0.01f,  0.02f, 0.01f, 0.0f, -0.01f,
                                              -0.02f, -0.01f, 0.0f,  0.01f, 0.0f};
  for (int f = 0; f < kFrames; ++f) {
    std::vector<Transform> pose = sk.rest;
    pose[0].translation.y = kHipsY[f];
    const int r = (f + kFrames / 2) % kFrames;  // the right leg is half a cycle later
    pose[1].rotation = Quat(kSwingW[f], kSwingX[f], 0.0f, 0.0f);
    pose[5].rotation = Quat(kSwingW[r], kSwingX[r], 0.0f, 0.0f);
    pose[2].rotation = Quat(kSwingW[r], kSwingX[r] * 0.5f, 0.0f, 0.0f);  // knees
    pose[6].rotation = Quat(kSwingW[f], kSwingX[f] * 0.5f, 0.0f, 0.0f);
    c.locals.insert(c.locals.end(), pose.begin(), pose.end());
  }
  for (int f = 0; f <= kFrames; ++f)
    c.root.push_back({0.0f, 0.05f * static_cast<float>(f), kYaw[f]});

  // Each phase one circular run; the right foot begins and ends Flying.
  using P = FootPhase;
  const P F = P::kFlying, L = P::kLanding, S = P::kSupporting, D = P::kDeparting;
  c.phases[static_cast<int>(Side::kRight)] = {F, F, L, S, S, S, S, D, F, F};
  c.phases[static_cast<int>(Side::kLeft)] = {S, S, D, F, F, F, F, L, S, S};
  return c;
}

QualitySettings make_settings() {
  QualitySettings s;  // every field distinct, so a swapped field shows
  s.max_ik_error = 0.05f;
  s.max_planted_drift = 0.002f;
  s.soft_ik_start = 0.97f;
  s.max_joint_jump = 0.26f;
  s.thigh_radius = 0.075f;
  s.shin_radius = 0.055f;
  s.foot_radius = 0.04f;
  s.collision_tolerance = 0.001f;
  s.max_pelvis_drop = 0.02f;
  s.max_timing_ratio = 1.75f;
  return s;
}

ParamBox make_box() {
  ParamBox b;
  b.turn = {-0.5f, 0.5f, 3};
  b.stride = {0.5f, 1.5f, 2};
  b.facing = {-0.25f, 0.25f, 1};
  b.cadence = {0.8f, 1.2f, 1};
  b.refine_levels = 2;
  return b;
}

QualitySample make_sample(float turn, float stride, float along, float across, float rate,
                          float quality, DiscardReason reason, float ik, float drift,
                          float jump, float separation) {
  QualitySample q;
  q.params = {turn, stride, -0.25f, 0.8f};
  q.outcome = {along, across, rate, -0.25f};
  q.quality = quality;
  q.reason = reason;
  q.ik_error = ik;
  q.planted_drift = drift;
  q.joint_jump = jump;
  q.min_separation = separation;
  // Distinct values per field, single operations only (see make_cycle()).
  q.terms = {0.9f, 0.8f, 0.7f, 0.6f};
  if (reason == DiscardReason::kIk) q.terms.reach = 0.0f;
  if (reason == DiscardReason::kContinuity) q.terms.continuity = 0.0f;
  if (reason == DiscardReason::kCollision) q.terms.clearance = 0.0f;
  q.ik_margin = 0.03f - ik;
  q.joint_speed_ratio = 1.25f;
  q.swing_speed_ratio = stride;
  return q;
}

std::vector<QualitySample> make_samples() {
  using R = DiscardReason;
  return {
      // The 3 x 2 grid (stride fastest here, since facing and cadence have one point).
      make_sample(-0.5f, 0.5f, 0.2f, 0.01f, -0.4f, 0.8f, R::kNone, 0.003f, 0.0005f, 0.02f, 0.08f),
      make_sample(-0.5f, 1.5f, 0.6f, 0.03f, -0.4f, 0.0f, R::kIk, 0.2f, 0.004f, 0.05f, 0.07f),
      make_sample(0.0f, 0.5f, 0.2f, 0.0f, 0.0f, 0.9f, R::kNone, 0.001f, 0.0002f, 0.01f, 0.09f),
      make_sample(0.0f, 1.5f, 0.6f, 0.0f, 0.0f, 0.0f, R::kCollision, 0.01f, 0.0003f, 0.03f,
                  -0.004f),
      make_sample(0.5f, 0.5f, 0.2f, -0.01f, 0.4f, 0.7f, R::kNone, 0.004f, 0.0006f, 0.02f, 0.06f),
      make_sample(0.5f, 1.5f, 0.6f, -0.03f, 0.4f, 0.0f, R::kContinuity, 0.02f, 0.0007f, 0.4f,
                  0.05f),
      // One refinement sample off the grid.
      make_sample(0.25f, 1.0f, 0.4f, -0.02f, 0.2f, 0.0f, R::kIk, 0.09f, 0.003f, 0.04f, 0.065f),
  };
}

std::shared_ptr<const MotionAsset> make_asset(std::vector<QualitySample> samples) {
  auto r = MotionAsset::create(make_cycle(), make_settings(), make_box(), std::move(samples));
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  return r.ok() ? *r : nullptr;
}
std::shared_ptr<const MotionAsset> make_asset() { return make_asset(make_samples()); }
// The same with a backward walk: its samples are the forward ones with the
// turn mirrored and the quality lowered a little (a version-3 file).
std::shared_ptr<const MotionAsset> make_backward_asset() {
  std::vector<QualitySample> back = make_samples();
  for (QualitySample& q : back) {
    q.params.turn = -q.params.turn;
    q.quality *= 0.75f;
  }
  auto r = MotionAsset::create(make_cycle(), make_settings(), make_box(), make_samples(), back);
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  return r.ok() ? *r : nullptr;
}

// ---------------------------------------------------------------------------
// Byte helpers.

uint32_t bits(float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  return u;
}
uint32_t get_u32(const Bytes& b, size_t at) {
  return b[at] | b[at + 1] << 8 | b[at + 2] << 16 | static_cast<uint32_t>(b[at + 3]) << 24;
}
uint64_t get_u64(const Bytes& b, size_t at) {
  return get_u32(b, at) | static_cast<uint64_t>(get_u32(b, at + 4)) << 32;
}
void put_u32(Bytes& b, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<uint8_t>(v >> (8 * k));
}
void put_u64(Bytes& b, size_t at, uint64_t v) {
  for (int k = 0; k < 8; ++k) b[at + k] = static_cast<uint8_t>(v >> (8 * k));
}
// After editing the payload: make the header agree again, so that only the
// payload checks can catch the edit.
void reseal(Bytes& b) {
  put_u64(b, kAssetPayloadSizeOffset, b.size() - kAssetHeaderSize);
  put_u64(b, kAssetHashOffset,
          asset_content_hash(std::span<const uint8_t>(b).subspan(kAssetHeaderSize)));
}

// Where things are in the file of make_asset(), derived independently from
// the layout documented in asset_file.h.
struct Layout {
  size_t joint_count = kAssetHeaderSize;
  size_t first_name_length = joint_count + 4;
  size_t parents = 0, rest = 0, leg_map = 0, fps = 0, frame_count = 0, locals = 0, root = 0,
         phases = 0, settings = 0, box = 0, sample_count = 0, samples = 0, end = 0;
  explicit Layout(const MotionAsset& a) {
    const Cycle& c = a.cycle();
    const uint64_t j = c.joint_count(), n = c.frame_count;
    parents = first_name_length;
    for (const std::string& name : c.skeleton.names) parents += 4 + name.size();
    rest = parents + 4 * j;
    leg_map = rest + kTransformBytes * j;
    fps = leg_map + 4 * 9;
    frame_count = fps + 4;
    locals = frame_count + 4;
    root = locals + kTransformBytes * n * j;
    phases = root + 12 * (n + 1);
    settings = phases + 2 * n;
    box = settings + 4 * 10;
    sample_count = box + 4 * (4 * 3 + 1);
    samples = sample_count + 4;
    end = samples + kSampleBytes * a.samples().size();
  }
};

Result<std::shared_ptr<const MotionAsset>> read(const Bytes& b) {
  return read_motion_asset(b, kSource);
}

// A rejected read: the code, and a message that names the source and contains `part`.
void expect_rejected(const Result<std::shared_ptr<const MotionAsset>>& r, StatusCode code,
                     const std::string& part) {
  ASSERT_FALSE(r.ok()) << "accepted although invalid";
  EXPECT_EQ(r.status().code(), code) << r.status().to_string();
  EXPECT_EQ(r.status().message().rfind(kSource, 0), 0u)
      << "message should start with the source name: " << r.status().message();
  EXPECT_NE(r.status().message().find(part), std::string::npos)
      << "message '" << r.status().message() << "' should contain '" << part << "'";
}

// The byte offset a message reports ("...: byte N: ...").
std::string at_byte(size_t offset) { return ": byte " + std::to_string(offset) + ": "; }

void expect_same_transform(const Transform& a, const Transform& b, const std::string& what) {
  const float va[10] = {a.translation.x, a.translation.y, a.translation.z, a.rotation.x,
                        a.rotation.y,    a.rotation.z,    a.rotation.w,    a.scale.x,
                        a.scale.y,       a.scale.z};
  const float vb[10] = {b.translation.x, b.translation.y, b.translation.z, b.rotation.x,
                        b.rotation.y,    b.rotation.z,    b.rotation.w,    b.scale.x,
                        b.scale.y,       b.scale.z};
  for (int k = 0; k < 10; ++k) EXPECT_EQ(bits(va[k]), bits(vb[k])) << what << " component " << k;
}

// Every stored field, bit for bit, plus what create() derives from them.
void expect_same_asset(const MotionAsset& want, const MotionAsset& got) {
  const Cycle& a = want.cycle();
  const Cycle& b = got.cycle();
  ASSERT_EQ(a.joint_count(), b.joint_count());
  EXPECT_EQ(a.skeleton.names, b.skeleton.names);
  EXPECT_EQ(a.skeleton.parents, b.skeleton.parents);
  for (int i = 0; i < a.joint_count(); ++i)
    expect_same_transform(a.skeleton.rest[i], b.skeleton.rest[i], "rest " + std::to_string(i));
  EXPECT_EQ(a.legs.hips, b.legs.hips);
  for (int s = 0; s < kSideCount; ++s) {
    EXPECT_EQ(a.legs.legs[s].upper, b.legs.legs[s].upper);
    EXPECT_EQ(a.legs.legs[s].lower, b.legs.legs[s].lower);
    EXPECT_EQ(a.legs.legs[s].foot, b.legs.legs[s].foot);
    EXPECT_EQ(a.legs.legs[s].toe, b.legs.legs[s].toe);
    EXPECT_EQ(a.phases[s], b.phases[s]) << side_name(static_cast<Side>(s));
  }
  EXPECT_EQ(bits(a.fps), bits(b.fps));
  ASSERT_EQ(a.frame_count, b.frame_count);
  ASSERT_EQ(a.locals.size(), b.locals.size());
  for (size_t i = 0; i < a.locals.size(); ++i)
    expect_same_transform(a.locals[i], b.locals[i], "local " + std::to_string(i));
  ASSERT_EQ(a.root.size(), b.root.size());
  for (size_t i = 0; i < a.root.size(); ++i) {
    EXPECT_EQ(bits(a.root[i].x), bits(b.root[i].x)) << "root " << i;
    EXPECT_EQ(bits(a.root[i].z), bits(b.root[i].z)) << "root " << i;
    EXPECT_EQ(bits(a.root[i].yaw), bits(b.root[i].yaw)) << "root " << i;
  }

  const QualitySettings& sa = want.settings();
  const QualitySettings& sb = got.settings();
  EXPECT_EQ(bits(sa.max_ik_error), bits(sb.max_ik_error));
  EXPECT_EQ(bits(sa.max_planted_drift), bits(sb.max_planted_drift));
  EXPECT_EQ(bits(sa.soft_ik_start), bits(sb.soft_ik_start));
  EXPECT_EQ(bits(sa.max_joint_jump), bits(sb.max_joint_jump));
  EXPECT_EQ(bits(sa.thigh_radius), bits(sb.thigh_radius));
  EXPECT_EQ(bits(sa.shin_radius), bits(sb.shin_radius));
  EXPECT_EQ(bits(sa.foot_radius), bits(sb.foot_radius));
  EXPECT_EQ(bits(sa.collision_tolerance), bits(sb.collision_tolerance));
  EXPECT_EQ(bits(sa.max_pelvis_drop), bits(sb.max_pelvis_drop));
  EXPECT_EQ(bits(sa.max_timing_ratio), bits(sb.max_timing_ratio));

  const ParamAxis* xa[] = {&want.box().turn, &want.box().stride, &want.box().facing,
                           &want.box().cadence};
  const ParamAxis* xb[] = {&got.box().turn, &got.box().stride, &got.box().facing,
                           &got.box().cadence};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(bits(xa[k]->min), bits(xb[k]->min)) << "axis " << k;
    EXPECT_EQ(bits(xa[k]->max), bits(xb[k]->max)) << "axis " << k;
    EXPECT_EQ(xa[k]->count, xb[k]->count) << "axis " << k;
  }
  EXPECT_EQ(want.box().refine_levels, got.box().refine_levels);

  ASSERT_EQ(want.samples().size(), got.samples().size());
  for (size_t i = 0; i < want.samples().size(); ++i) {
    const QualitySample& p = want.samples()[i];
    const QualitySample& q = got.samples()[i];
    const float vp[] = {p.params.turn,          p.params.stride,         p.params.facing,
                        p.params.cadence,       p.outcome.speed_along,   p.outcome.speed_across,
                        p.outcome.turn_rate,    p.outcome.facing_offset, p.quality,
                        p.ik_error,             p.planted_drift,         p.joint_jump,
                        p.min_separation,       p.terms.reach,           p.terms.continuity,
                        p.terms.clearance,      p.terms.timing,          p.ik_margin,
                        p.joint_speed_ratio,    p.swing_speed_ratio};
    const float vq[] = {q.params.turn,          q.params.stride,         q.params.facing,
                        q.params.cadence,       q.outcome.speed_along,   q.outcome.speed_across,
                        q.outcome.turn_rate,    q.outcome.facing_offset, q.quality,
                        q.ik_error,             q.planted_drift,         q.joint_jump,
                        q.min_separation,       q.terms.reach,           q.terms.continuity,
                        q.terms.clearance,      q.terms.timing,          q.ik_margin,
                        q.joint_speed_ratio,    q.swing_speed_ratio};
    for (size_t k = 0; k < std::size(vp); ++k)
      EXPECT_EQ(bits(vp[k]), bits(vq[k])) << "sample " << i << " float " << k;
    EXPECT_EQ(p.reason, q.reason) << "sample " << i;
  }

  // Derived on load; equal inputs must give equal geometry.
  EXPECT_EQ(want.valid_sample_count(), got.valid_sample_count());
  for (Side s : {Side::kLeft, Side::kRight}) {
    EXPECT_EQ(bits(want.leg(s).upper_length), bits(got.leg(s).upper_length));
    EXPECT_EQ(bits(want.leg(s).lower_length), bits(got.leg(s).lower_length));
    EXPECT_EQ(want.timeline(s).support_start, got.timeline(s).support_start);
    EXPECT_EQ(want.timeline(s).flight_start, got.timeline(s).flight_start);
  }
}

Bytes read_file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_file_bytes(const fs::path& path, const Bytes& b) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// ---------------------------------------------------------------------------
// Round trip and layout.

TEST(AssetFileHash, IsFnv1a64) {
  // Published FNV-1a 64 test vectors.
  auto h = [](const std::string& s) {
    return asset_content_hash({reinterpret_cast<const uint8_t*>(s.data()), s.size()});
  };
  EXPECT_EQ(h(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(h("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(h("foobar"), 0x85944171f73967e8ull);
}

TEST(AssetFileRoundTrip, SerializeReadSerializeGivesIdenticalBytes) {
  auto asset = make_asset();
  ASSERT_TRUE(asset);
  const Bytes first = serialize_motion_asset(*asset);
  auto loaded = read(first);
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  EXPECT_EQ(serialize_motion_asset(**loaded), first);
}

TEST(AssetFileRoundTrip, EveryFieldSurvives) {
  auto asset = make_asset();
  ASSERT_TRUE(asset);
  auto loaded = read(serialize_motion_asset(*asset));
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  expect_same_asset(*asset, **loaded);
  EXPECT_EQ((*loaded)->valid_sample_count(), 3);
}

TEST(AssetFileRoundTrip, HeaderAndLayoutAreAsDocumented) {
  auto asset = make_asset();
  ASSERT_TRUE(asset);
  const Bytes b = serialize_motion_asset(*asset);
  const Layout l(*asset);
  ASSERT_EQ(b.size(), l.end);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "GAIT");
  EXPECT_EQ(get_u32(b, kAssetVersionOffset), 2u);  // no backward walk: version 2
  EXPECT_EQ(get_u32(b, kAssetFlagsOffset), 0u);
  EXPECT_EQ(get_u64(b, kAssetPayloadSizeOffset), b.size() - kAssetHeaderSize);
  EXPECT_EQ(get_u64(b, kAssetHashOffset),
            asset_content_hash(std::span<const uint8_t>(b).subspan(kAssetHeaderSize)));
  EXPECT_EQ(get_u32(b, l.joint_count), static_cast<uint32_t>(kJoints));
  EXPECT_EQ(get_u32(b, l.first_name_length), 4u);  // "hips"
  EXPECT_EQ(get_u32(b, l.parents), 0xffffffffu);   // hips is a root
  EXPECT_EQ(get_u32(b, l.rest + 4), bits(0.9f));   // hips rest translation.y
  EXPECT_EQ(get_u32(b, l.rest + 24), bits(1.0f));  // hips rest rotation.w (x y z w order)
  EXPECT_EQ(get_u32(b, l.leg_map + 4 * 5), 5u);    // right upper leg
  EXPECT_EQ(get_u32(b, l.fps), bits(30.0f));
  EXPECT_EQ(get_u32(b, l.frame_count), static_cast<uint32_t>(kFrames));
  EXPECT_EQ(get_u32(b, l.locals + 4), bits(0.90f));  // frame 0 hips translation.y
  EXPECT_EQ(get_u32(b, l.root + 12 * kFrames + 4), bits(0.05f * 10.0f));  // root[N].z
  EXPECT_EQ(b[l.phases + 2], static_cast<uint8_t>(FootPhase::kDeparting));           // left
  EXPECT_EQ(b[l.phases + kFrames + 2], static_cast<uint8_t>(FootPhase::kLanding));  // right
  EXPECT_EQ(get_u32(b, l.settings + 4 * 8), bits(0.02f));  // max_pelvis_drop
  EXPECT_EQ(get_u32(b, l.settings + 4 * 9), bits(1.75f));  // max_timing_ratio, the last
  EXPECT_EQ(get_u32(b, l.box + 8), 3u);                   // turn count
  EXPECT_EQ(get_u32(b, l.box + 4 * 12), 2u);              // refine_levels
  EXPECT_EQ(get_u32(b, l.sample_count), 7u);
  EXPECT_EQ(b[l.samples + kSampleBytes * 3 + 36], static_cast<uint8_t>(DiscardReason::kCollision));
  EXPECT_EQ(get_u32(b, l.samples + kSampleBytes * 3 + 49), bits(-0.004f));  // min_separation
  // The version-2 fields: the terms, then the three measures behind them.
  EXPECT_EQ(get_u32(b, l.samples + kSampleBytes * 3 + 53), bits(0.9f));   // terms.reach
  EXPECT_EQ(get_u32(b, l.samples + kSampleBytes * 3 + 61), bits(0.0f));   // terms.clearance
  EXPECT_EQ(get_u32(b, l.samples + kSampleBytes * 3 + 65), bits(0.6f));   // terms.timing
  EXPECT_EQ(get_u32(b, l.samples + kSampleBytes * 3 + 73), bits(1.25f));  // joint_speed_ratio
  EXPECT_EQ(get_u32(b, l.samples + kSampleBytes * 3 + 77), bits(1.5f));   // swing_speed_ratio
}

TEST(AssetFileRoundTrip, NoSamplesRoundTrips) {
  auto asset = make_asset({});
  ASSERT_TRUE(asset);
  const Bytes b = serialize_motion_asset(*asset);
  auto loaded = read(b);
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  EXPECT_TRUE((*loaded)->samples().empty());
  EXPECT_EQ(serialize_motion_asset(**loaded), b);
}

TEST(AssetFileRoundTrip, UnusualFloatsAreBitExact) {
  Cycle c = make_cycle();
  c.locals[3].translation.x = -0.0f;
  c.locals[4].translation.z = std::numeric_limits<float>::denorm_min();
  // (Poses are bounded since a fuzz finding: an extreme but valid scale.)
  c.locals[5].scale.y = 1.0f + std::numeric_limits<float>::epsilon();
  c.locals[6].rotation.y = -std::numeric_limits<float>::min();  // smallest normal
  std::vector<QualitySample> samples = make_samples();
  samples[0].min_separation = -0.0f;
  samples[1].planted_drift = 1e-40f;  // subnormal
  samples[2].outcome.turn_rate = -std::numeric_limits<float>::max();
  auto asset = MotionAsset::create(c, make_settings(), make_box(), samples);
  ASSERT_TRUE(asset.ok()) << asset.status().to_string();
  const Bytes b = serialize_motion_asset(**asset);
  auto loaded = read(b);
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  expect_same_asset(**asset, **loaded);
  EXPECT_TRUE(std::signbit((*loaded)->cycle().locals[3].translation.x));
  EXPECT_TRUE(std::signbit((*loaded)->samples()[0].min_separation));
}

// ---------------------------------------------------------------------------
// Files.

TEST(AssetFileIo, WriteThenLoad) {
  auto asset = make_asset();
  ASSERT_TRUE(asset);
  const fs::path path = test::temp_dir("asset_file") / "walk.gait";
  ASSERT_TRUE(write_motion_asset(*asset, path.string()).ok());
  EXPECT_EQ(read_file_bytes(path), serialize_motion_asset(*asset));
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  auto loaded = load_motion_asset(path.string());
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  expect_same_asset(*asset, **loaded);
}

TEST(AssetFileIo, WriteReplacesAnExistingFile) {
  const fs::path path = test::temp_dir("asset_file") / "replaced.gait";
  auto first = make_asset();
  auto second = make_asset({});
  ASSERT_TRUE(first && second);
  ASSERT_TRUE(write_motion_asset(*first, path.string()).ok());
  ASSERT_TRUE(write_motion_asset(*second, path.string()).ok());
  auto loaded = load_motion_asset(path.string());
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  EXPECT_TRUE((*loaded)->samples().empty());
}

TEST(AssetFileIo, MissingFileIsNotFound) {
  const fs::path path = test::temp_dir("asset_file") / "no_such_asset.gait";
  fs::remove(path);
  auto r = load_motion_asset(path.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound) << r.status().to_string();
  EXPECT_NE(r.status().message().find(path.string()), std::string::npos);
}

TEST(AssetFileIo, DirectoryIsIoError) {
  const fs::path dir = test::temp_dir("asset_file") / "a_directory.gait";
  fs::create_directories(dir);
  auto r = load_motion_asset(dir.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIoError) << r.status().to_string();
  EXPECT_NE(r.status().message().find(dir.string()), std::string::npos);
}

TEST(AssetFileIo, WriteIntoMissingDirectoryIsIoError) {
  auto asset = make_asset();
  ASSERT_TRUE(asset);
  const fs::path path = test::temp_dir("asset_file") / "missing_dir" / "x" / "walk.gait";
  fs::remove_all(path.parent_path());
  const Status s = write_motion_asset(*asset, path.string());
  EXPECT_EQ(s.code(), StatusCode::kIoError) << s.to_string();
  EXPECT_FALSE(fs::exists(path));
}

TEST(AssetFileIo, WriterRefusesNonFiniteSampleMeasure) {
  // create() does not check joint_jump; the loader does, so the writer must.
  std::vector<QualitySample> samples = make_samples();
  samples[2].joint_jump = std::numeric_limits<float>::quiet_NaN();
  auto asset = make_asset(samples);
  ASSERT_TRUE(asset);
  const fs::path path = test::temp_dir("asset_file") / "nan_sample.gait";
  fs::remove(path);
  const Status s = write_motion_asset(*asset, path.string());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.to_string();
  EXPECT_NE(s.message().find("sample 2 joint_jump is not finite"), std::string::npos)
      << s.message();
  EXPECT_FALSE(fs::exists(path));
}

TEST(AssetFileIo, WriterRefusesOverlongJointName) {
  Cycle c = make_cycle();
  c.skeleton.names[8] = std::string(kMaxJointNameBytes + 1, 't');
  auto asset = MotionAsset::create(c, make_settings(), make_box(), make_samples());
  ASSERT_TRUE(asset.ok()) << asset.status().to_string();
  const fs::path path = test::temp_dir("asset_file") / "long_name.gait";
  fs::remove(path);
  const Status s = write_motion_asset(**asset, path.string());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.to_string();
  EXPECT_NE(s.message().find("joint 8 name length 1025 is longer than 1024"), std::string::npos)
      << s.message();
  EXPECT_FALSE(fs::exists(path));
}

TEST(AssetFileIo, LoadChecksTheHeaderOfATruncatedFile) {
  auto asset = make_asset();
  ASSERT_TRUE(asset);
  Bytes b = serialize_motion_asset(*asset);
  const size_t payload = b.size() - kAssetHeaderSize;
  b.resize(b.size() - 100);
  const fs::path path = test::temp_dir("asset_file") / "truncated.gait";
  write_file_bytes(path, b);
  auto r = load_motion_asset(path.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << r.status().to_string();
  EXPECT_NE(r.status().message().find("truncated: header says " + std::to_string(payload) +
                                      " bytes of payload, file has " +
                                      std::to_string(payload - 100)),
            std::string::npos)
      << r.status().message();
}

TEST(AssetFileIo, LoadRefusesATextFile) {
  const fs::path path = test::temp_dir("asset_file") / "not_an_asset.gait";
  const std::string text = "HIERARCHY\nROOT Hips\n{\n}\n";
  write_file_bytes(path, Bytes(text.begin(), text.end()));
  auto r = load_motion_asset(path.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << r.status().to_string();
  EXPECT_NE(r.status().message().find("not a Gait asset (tag 'HIER'"), std::string::npos)
      << r.status().message();
}

TEST(AssetFileRoundTrip, TheBackwardWalkMakesVersionThree) {
  auto asset = make_backward_asset();
  ASSERT_TRUE(asset);
  ASSERT_NE(asset->backward(), nullptr);
  const Bytes b = serialize_motion_asset(*asset);
  EXPECT_EQ(get_u32(b, kAssetVersionOffset), 3u);
  // Version 2's bytes, then the backward samples' count and records.
  const Bytes v2 = serialize_motion_asset(*make_asset());
  ASSERT_EQ(b.size(), v2.size() + 4 + kSampleBytes * asset->backward_samples().size());
  EXPECT_TRUE(std::equal(v2.begin() + kAssetHeaderSize, v2.end(), b.begin() + kAssetHeaderSize));
  EXPECT_EQ(get_u32(b, v2.size()), static_cast<uint32_t>(asset->backward_samples().size()));
  auto loaded = read(b);
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  expect_same_asset(*asset, **loaded);
  ASSERT_NE((*loaded)->backward(), nullptr);
  // The backward walk is the cycle played in reverse, with its own samples.
  expect_same_asset(*asset->backward(), *(*loaded)->backward());
  EXPECT_TRUE((*loaded)->backward()->cycle().backward);
  EXPECT_EQ(serialize_motion_asset(**loaded), b);
}

TEST(AssetFileCorruptV3, AnEmptyOrMissingBackwardSectionIsCorrupt) {
  auto asset = make_backward_asset();
  ASSERT_TRUE(asset);
  const size_t v2_size = serialize_motion_asset(*make_asset()).size();
  Bytes b = serialize_motion_asset(*asset);
  // A count of 0: version 3 is written only with a backward walk.
  Bytes zero(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(v2_size));
  zero.insert(zero.end(), {0, 0, 0, 0});
  put_u64(zero, kAssetPayloadSizeOffset, zero.size() - kAssetHeaderSize);
  reseal(zero);
  expect_rejected(read(zero), StatusCode::kCorrupt, "backward sample count is 0; expected at least 1");
  // No section at all.
  Bytes none(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(v2_size));
  put_u64(none, kAssetPayloadSizeOffset, none.size() - kAssetHeaderSize);
  reseal(none);
  expect_rejected(read(none), StatusCode::kCorrupt, "backward sample count");
}

TEST(AssetFileIo, LoadRefusesANewerVersion) {
  auto asset = make_asset();
  ASSERT_TRUE(asset);
  Bytes b = serialize_motion_asset(*asset);
  put_u32(b, kAssetVersionOffset, kAssetVersion + 1);
  const fs::path path = test::temp_dir("asset_file") / "v_next.gait";
  write_file_bytes(path, b);
  auto r = load_motion_asset(path.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUnsupported) << r.status().to_string();
}

// ---------------------------------------------------------------------------
// Header.

class AssetFileCorrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    asset_ = make_asset();
    ASSERT_TRUE(asset_);
    bytes_ = serialize_motion_asset(*asset_);
  }
  Layout layout() const { return Layout(*asset_); }
  std::shared_ptr<const MotionAsset> asset_;
  Bytes bytes_;
};

TEST_F(AssetFileCorrupt, WrongTag) {
  std::memcpy(bytes_.data(), "glTF", 4);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(0) + "not a Gait asset (tag 'glTF', expected 'GAIT')");
}

TEST_F(AssetFileCorrupt, UnprintableTagIsEscaped) {
  bytes_[1] = 0x00;
  bytes_[2] = 0xff;
  expect_rejected(read(bytes_), StatusCode::kCorrupt, "not a Gait asset (tag 'G\\x00\\xffT'");
}

TEST_F(AssetFileCorrupt, NewerVersionIsUnsupported) {
  put_u32(bytes_, kAssetVersionOffset, 4);
  expect_rejected(read(bytes_), StatusCode::kUnsupported,
                  at_byte(4) + "asset version 4 is newer than this Gait (3)");
}

TEST_F(AssetFileCorrupt, VersionOneIsUnsupportedAndAsksForARebake) {
  // Version 1's quality was ungraded: a minimum quality would mean something
  // else in it, so it is refused rather than read with guessed terms.
  put_u32(bytes_, kAssetVersionOffset, 1);
  expect_rejected(read(bytes_), StatusCode::kUnsupported,
                  at_byte(4) + "asset version 1 holds the ungraded quality");
  expect_rejected(read(bytes_), StatusCode::kUnsupported, "rebake it with this Gait (version 3)");
}

TEST_F(AssetFileCorrupt, QualityTermOutsideTheUnitRangeIsRejected) {
  // terms.timing of sample 2: 1.5 is finite but not a term.
  put_u32(bytes_, layout().samples + kSampleBytes * 2 + 65, bits(1.5f));
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt, "quality term outside [0, 1]");
}

TEST_F(AssetFileCorrupt, VersionZeroIsCorrupt) {
  put_u32(bytes_, kAssetVersionOffset, 0);
  expect_rejected(read(bytes_), StatusCode::kCorrupt, at_byte(4) + "asset version 0 is invalid");
}

TEST_F(AssetFileCorrupt, UnknownFlagsAreCorrupt) {
  put_u32(bytes_, kAssetFlagsOffset, 4);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(8) + "flags 0x0000000000000004 are not defined in version 2");
}

TEST_F(AssetFileCorrupt, HashMismatch) {
  put_u64(bytes_, kAssetHashOffset, get_u64(bytes_, kAssetHashOffset) + 1);
  expect_rejected(read(bytes_), StatusCode::kCorrupt, at_byte(20) + "content hash mismatch");
}

TEST_F(AssetFileCorrupt, TruncatedAtEveryCutPoint) {
  const size_t payload = bytes_.size() - kAssetHeaderSize;
  for (size_t cut = 0; cut < bytes_.size(); ++cut) {
    const Bytes b(bytes_.begin(), bytes_.begin() + cut);
    auto r = read(b);
    ASSERT_FALSE(r.ok()) << "accepted a file cut at " << cut;
    ASSERT_EQ(r.status().code(), StatusCode::kCorrupt) << r.status().to_string();
    const std::string want =
        cut < kAssetHeaderSize
            ? "truncated: file has " + std::to_string(cut) + " bytes, a Gait header needs 28"
            : "truncated: header says " + std::to_string(payload) +
                  " bytes of payload, file has " + std::to_string(cut - kAssetHeaderSize);
    ASSERT_NE(r.status().message().find(want), std::string::npos)
        << "cut " << cut << ": " << r.status().message();
  }
}

TEST_F(AssetFileCorrupt, TrailingBytesAfterThePayload) {
  const size_t payload = bytes_.size() - kAssetHeaderSize;
  bytes_.insert(bytes_.end(), {0, 0, 0});
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(bytes_.size() - 3) + "trailing garbage: header says " +
                      std::to_string(payload) + " bytes of payload, file has " +
                      std::to_string(payload + 3));
}

TEST_F(AssetFileCorrupt, EveryHeaderBitFlipIsRejected) {
  for (size_t at = 0; at < kAssetHeaderSize; ++at)
    for (int bit = 0; bit < 8; ++bit) {
      Bytes b = bytes_;
      b[at] ^= static_cast<uint8_t>(1u << bit);
      auto r = read(b);
      ASSERT_FALSE(r.ok()) << "accepted a flip of bit " << bit << " of header byte " << at;
      const uint32_t version = get_u32(b, kAssetVersionOffset);
      // Newer versions, and version 1, are unsupported rather than corrupt.
      const bool newer = at >= kAssetVersionOffset && at < kAssetFlagsOffset &&
                         (version > kAssetVersion || version == 1);
      EXPECT_EQ(r.status().code(), newer ? StatusCode::kUnsupported : StatusCode::kCorrupt)
          << "byte " << at << " bit " << bit << ": " << r.status().to_string();
    }
}

TEST_F(AssetFileCorrupt, EveryPayloadBitFlipFailsTheHash) {
  // FNV-1a detects every single-byte change, so this must hold for all.
  for (size_t at = kAssetHeaderSize; at < bytes_.size(); ++at) {
    Bytes b = bytes_;
    b[at] ^= static_cast<uint8_t>(1u << (at % 8));
    auto r = read(b);
    ASSERT_FALSE(r.ok()) << "accepted a flip at byte " << at;
    ASSERT_NE(r.status().message().find("content hash mismatch"), std::string::npos)
        << "byte " << at << ": " << r.status().message();
  }
}

// ---------------------------------------------------------------------------
// Payload (each edit resealed, so that only the payload checks catch it).

TEST_F(AssetFileCorrupt, AnyResealedByteEditIsRejectedOrCanonical) {
  // The parser on garbage that passes the hash: never a crash; anything it
  // accepts must be exactly what the writer would write for the result.
  for (size_t at = kAssetHeaderSize; at < bytes_.size(); ++at)
    for (uint8_t v : {uint8_t{0x00}, uint8_t{0xff}, static_cast<uint8_t>(bytes_[at] ^ 0x80)}) {
      Bytes b = bytes_;
      b[at] = v;
      reseal(b);
      auto r = read(b);
      if (r.ok()) {
        ASSERT_EQ(serialize_motion_asset(**r), b) << "byte " << at << " = " << int{v};
      } else {
        ASSERT_EQ(r.status().code(), StatusCode::kCorrupt)
            << "byte " << at << ": " << r.status().to_string();
      }
    }
}

// Lying counts: the hash is right, the count is huge but still a valid int
// (0x7fffffff), so only the check against the bytes left can catch it. An
// implementation that allocated first would ask for tens of GB here and throw
// std::bad_alloc (or be killed), which fails the test.
TEST_F(AssetFileCorrupt, LyingJointCount) {
  const Layout l = layout();
  put_u32(bytes_, l.joint_count, 0x7fffffffu);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.joint_count) + "joint count 2147483647 is more than the");
}

TEST_F(AssetFileCorrupt, JointCountBeyondInt) {
  const Layout l = layout();
  put_u32(bytes_, l.joint_count, 0xffffffffu);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.joint_count) + "joint count 4294967295 is more than the");
}

TEST_F(AssetFileCorrupt, JointCountJustTooLarge) {
  // Small enough to pass a sanity limit, too large for the bytes left.
  const Layout l = layout();
  const uint32_t lie = static_cast<uint32_t>((bytes_.size() - l.first_name_length) / 49 + 1);
  put_u32(bytes_, l.joint_count, lie);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  "joint count " + std::to_string(lie) + " is more than the");
}

TEST_F(AssetFileCorrupt, ZeroJoints) {
  const Layout l = layout();
  put_u32(bytes_, l.joint_count, 0);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.joint_count) + "joint count is 0");
}

TEST_F(AssetFileCorrupt, LyingNameLength) {
  const Layout l = layout();
  put_u32(bytes_, l.first_name_length, 0xffffffffu);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.first_name_length) +
                      "joint 0 name length 4294967295 is longer than 1024");
}

TEST_F(AssetFileCorrupt, NameLongerThanThePayload) {
  // A one-joint payload whose name length (within the limit) runs off the end.
  Bytes b(bytes_.begin(), bytes_.begin() + kAssetHeaderSize);
  b.resize(kAssetHeaderSize + 4 + 4 + 100, 'x');
  put_u32(b, kAssetHeaderSize, 1);
  put_u32(b, kAssetHeaderSize + 4, 600);
  reseal(b);
  expect_rejected(read(b), StatusCode::kCorrupt,
                  at_byte(kAssetHeaderSize + 8) +
                      "payload ends inside joint 0 name (needs 600 bytes, 100 left)");
}

TEST_F(AssetFileCorrupt, EmptyJointName) {
  const Layout l = layout();
  const size_t len = get_u32(bytes_, l.first_name_length);
  bytes_.erase(bytes_.begin() + l.first_name_length + 4,
               bytes_.begin() + l.first_name_length + 4 + len);
  put_u32(bytes_, l.first_name_length, 0);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.first_name_length) + "joint 0 name is empty");
}

TEST_F(AssetFileCorrupt, NulInJointName) {
  const Layout l = layout();
  bytes_[l.first_name_length + 4 + 2] = 0;  // "hi\0s"
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.first_name_length + 6) + "joint 0 name contains a NUL byte");
}

TEST_F(AssetFileCorrupt, ParentAfterChild) {
  const Layout l = layout();
  put_u32(bytes_, l.parents + 4 * 1, 5);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.parents + 4) + "joint 'left_upper' has parent 5; expected -1 or a "
                                           "joint before it (0..0)");
}

TEST_F(AssetFileCorrupt, LegJointOutOfRange) {
  const Layout l = layout();
  put_u32(bytes_, l.leg_map, kJoints);  // hips
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.leg_map) + "leg map hips is joint 9; expected 0..8");
}

TEST_F(AssetFileCorrupt, ContentThatCreateRejects) {
  // In range but not a leg: the left upper leg is the right one.
  const Layout l = layout();
  put_u32(bytes_, l.leg_map + 4, 5);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt, "asset content is invalid: leg map: left");
}

TEST_F(AssetFileCorrupt, LyingFrameCount) {
  const Layout l = layout();
  put_u32(bytes_, l.frame_count, 0x7fffffffu);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.frame_count) + "frame count 2147483647 is more than the");
}

TEST_F(AssetFileCorrupt, FrameCountBeyondInt) {
  const Layout l = layout();
  put_u32(bytes_, l.frame_count, 0x80000000u);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt, "frame count 2147483648 is more than the");
}

TEST_F(AssetFileCorrupt, NonFiniteLocal) {
  const Layout l = layout();
  put_u32(bytes_, l.locals + kTransformBytes * (kJoints + 3) + 4, 0x7fc00000u);  // NaN
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.locals + kTransformBytes * (kJoints + 3) + 4) +
                      "frame 1 joint 'left_foot' local translation.y is not finite");
}

TEST_F(AssetFileCorrupt, NonFiniteFps) {
  const Layout l = layout();
  put_u32(bytes_, l.fps, 0x7f800000u);  // +inf
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt, at_byte(l.fps) + "fps is not finite");
}

TEST_F(AssetFileCorrupt, NonFiniteRootFrame) {
  const Layout l = layout();
  put_u32(bytes_, l.root + 12 * 4 + 8, 0xff800000u);  // -inf
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.root + 56) + "root frame 4 yaw is not finite");
}

TEST_F(AssetFileCorrupt, PhaseOutOfRange) {
  const Layout l = layout();
  bytes_[l.phases + kFrames + 3] = kFootPhaseCount;
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.phases + kFrames + 3) +
                      "right foot phase of frame 3 is 4; expected 0..3");
}

TEST_F(AssetFileCorrupt, NonFiniteSetting) {
  const Layout l = layout();
  put_u32(bytes_, l.settings + 4 * 2, 0x7fc00000u);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.settings + 8) + "settings soft_ik_start is not finite");
}

TEST_F(AssetFileCorrupt, BoxCountThatCreateRejects) {
  const Layout l = layout();
  put_u32(bytes_, l.box + 12 + 8, 0);  // stride count
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt, "asset content is invalid: box.stride");
}

TEST_F(AssetFileCorrupt, LyingSampleCount) {
  const Layout l = layout();
  put_u32(bytes_, l.sample_count, 0x7fffffffu);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.sample_count) + "sample count 2147483647 is more than the");
}

TEST_F(AssetFileCorrupt, SampleCountOneTooMany) {
  const Layout l = layout();
  put_u32(bytes_, l.sample_count, static_cast<uint32_t>(asset_->samples().size() + 1));
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.sample_count) + "sample count 8 is more than the 567 bytes left");
}

TEST_F(AssetFileCorrupt, DiscardReasonOutOfRange) {
  const Layout l = layout();
  bytes_[l.samples + kSampleBytes * 4 + 36] = 9;
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.samples + kSampleBytes * 4 + 36) +
                      "sample 4 reason is 9; expected 0..3");
}

TEST_F(AssetFileCorrupt, NonFiniteSampleMeasure) {
  const Layout l = layout();
  put_u32(bytes_, l.samples + kSampleBytes * 6 + 49, 0x7f800000u);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(l.samples + kSampleBytes * 6 + 49) +
                      "sample 6 min_separation is not finite");
}

TEST_F(AssetFileCorrupt, TrailingBytesInsideThePayload) {
  bytes_.insert(bytes_.end(), {1, 2, 3});
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt,
                  at_byte(bytes_.size() - 3) +
                      "trailing garbage: 3 bytes inside the payload after the last sample");
}

TEST_F(AssetFileCorrupt, SamplesCutShortFailTheCountCheck) {
  // The count says 7 samples, but the last one is cut short: the count check
  // catches it before any sample is read.
  bytes_.resize(bytes_.size() - 10);
  put_u32(bytes_, layout().sample_count, 7);
  reseal(bytes_);
  expect_rejected(read(bytes_), StatusCode::kCorrupt, "sample count 7 is more than the");
}

// ---------------------------------------------------------------------------
// The frozen files.

fs::path frozen_path(int version) {
  return fs::path(GAIT_SOURCE_DIR) / "tests" / "data" /
         ("asset_v" + std::to_string(version) + "_small.gait");
}

TEST(AssetFileFrozen, V2SmallLoadsWithExpectedContents) {
  const fs::path path = frozen_path(2);
  if (const char* env = std::getenv("GAIT_REGENERATE_FROZEN"); env && std::string(env) == "1") {
    // Only while the writer writes this asset as version 2: a writer that has
    // moved on must add a file of its own, never overwrite this one.
    auto asset = make_asset();
    ASSERT_TRUE(asset);
    ASSERT_EQ(get_u32(serialize_motion_asset(*asset), kAssetVersionOffset), 2u)
        << "refusing to regenerate the version-2 frozen file";
    fs::create_directories(path.parent_path());
    const Status s = write_motion_asset(*asset, path.string());
    ASSERT_TRUE(s.ok()) << s.to_string();
    std::cout << "regenerated " << path << "\n";
  }
  ASSERT_TRUE(fs::exists(path)) << path << " is missing";
  const Bytes b = read_file_bytes(path);
  EXPECT_EQ(get_u32(b, kAssetVersionOffset), 2u);

  auto r = load_motion_asset(path.string());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const MotionAsset& a = **r;
  // Facts of the file written out by hand, independent of the builder.
  EXPECT_EQ(a.cycle().joint_count(), 9);
  EXPECT_EQ(a.cycle().skeleton.names[3], "left_foot");
  EXPECT_EQ(a.cycle().skeleton.parents[8], 7);
  EXPECT_EQ(a.cycle().legs.legs[1].toe, 8);
  EXPECT_EQ(a.cycle().frame_count, 10);
  EXPECT_EQ(a.cycle().fps, 30.0f);
  EXPECT_EQ(a.cycle().locals[2 * 9 + 1].rotation.x, 0.2f);  // frame 2 left thigh
  EXPECT_EQ(a.cycle().root[10].z, 0.5f);
  EXPECT_EQ(a.cycle().phase(Side::kRight, 0), FootPhase::kFlying);
  EXPECT_EQ(a.cycle().phase(Side::kLeft, 7), FootPhase::kLanding);
  EXPECT_EQ(a.settings().max_pelvis_drop, 0.02f);
  EXPECT_EQ(a.settings().max_timing_ratio, 1.75f);
  EXPECT_EQ(a.box().turn.count, 3);
  EXPECT_EQ(a.box().refine_levels, 2);
  ASSERT_EQ(a.samples().size(), 7u);
  EXPECT_EQ(a.samples()[3].reason, DiscardReason::kCollision);
  EXPECT_EQ(a.samples()[3].min_separation, -0.004f);
  EXPECT_EQ(a.samples()[3].terms.clearance, 0.0f);
  EXPECT_EQ(a.samples()[0].terms.timing, 0.6f);
  EXPECT_EQ(a.samples()[6].params.stride, 1.0f);
  EXPECT_EQ(a.samples()[6].swing_speed_ratio, 1.0f);
  EXPECT_EQ(a.valid_sample_count(), 3);
  // And every field, bit for bit, against the builder that wrote it.
  auto want = make_asset();
  ASSERT_TRUE(want);
  expect_same_asset(*want, a);
}

TEST(AssetFileFrozen, CurrentWriterReproducesTheV2Bytes) {
  // An asset without a backward walk is written as version 2, as it was.
  const Bytes frozen = read_file_bytes(frozen_path(2));
  ASSERT_FALSE(frozen.empty()) << frozen_path(2) << " is missing";
  auto asset = make_asset();
  ASSERT_TRUE(asset);
  EXPECT_EQ(serialize_motion_asset(*asset), frozen)
      << "the version-2 layout changed; bump kAssetVersion and add a frozen file";
}

TEST(AssetFileFrozen, V1SmallIsRefusedAskingForARebake) {
  // An asset shipped with version 1: its header is intact, and the loader
  // says what to do with it instead of calling it corrupt.
  const fs::path path = frozen_path(1);
  ASSERT_TRUE(fs::exists(path)) << path << " is missing";
  EXPECT_EQ(get_u32(read_file_bytes(path), kAssetVersionOffset), 1u);
  auto r = load_motion_asset(path.string());
  ASSERT_FALSE(r.ok()) << "a version-1 asset loaded";
  EXPECT_EQ(r.status().code(), StatusCode::kUnsupported) << r.status().to_string();
  EXPECT_NE(r.status().message().find("asset_v1_small.gait: byte 4: asset version 1"),
            std::string::npos)
      << r.status().message();
  EXPECT_NE(r.status().message().find("rebake"), std::string::npos) << r.status().message();
}

}  // namespace
}  // namespace gait
