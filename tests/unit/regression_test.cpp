// Regression tests for what the fuzz harnesses (tests/fuzz/) found.
// Each test is one finding: the input (built here from the frozen asset, so
// the test needs no fuzz build), what used to happen, and what must happen
// now. docs/fuzz-findings.md lists the same inputs with their messages.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gait/runtime/asset_file.h"
#include "gait/runtime/cycle.h"
#include "gait/runtime/controller.h"
#include "gait/runtime/param_index.h"
#include "test_support.h"

namespace gait {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes frozen_bytes() {
  std::ifstream in(std::filesystem::path(GAIT_SOURCE_DIR) / "tests" / "data" /
                       "asset_v2_small.gait",
                   std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

uint32_t get_u32(const Bytes& b, size_t at) {
  return b[at] | b[at + 1] << 8 | b[at + 2] << 16 | static_cast<uint32_t>(b[at + 3]) << 24;
}

void put_f32(Bytes& b, size_t at, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<uint8_t>(u >> (8 * k));
}

// What the fuzzer does before parsing: make the header's payload size and
// content hash agree with the edited payload.
void reseal(Bytes& b) {
  const uint64_t size = b.size() - kAssetHeaderSize;
  const uint64_t hash =
      asset_content_hash(std::span<const uint8_t>(b).subspan(kAssetHeaderSize));
  for (int k = 0; k < 8; ++k) {
    b[kAssetPayloadSizeOffset + k] = static_cast<uint8_t>(size >> (8 * k));
    b[kAssetHashOffset + k] = static_cast<uint8_t>(hash >> (8 * k));
  }
}

// Byte offset of frame `frame`, joint `joint`'s local transform (10 floats:
// translation xyz, rotation xyzw, scale xyz), walked from the file's own
// counts (layout in gait/runtime/asset_file.h).
size_t local_offset(const Bytes& b, int frame, int joint) {
  const uint32_t joints = get_u32(b, kAssetHeaderSize);
  size_t at = kAssetHeaderSize + 4;
  for (uint32_t j = 0; j < joints; ++j) at += 4 + get_u32(b, at);  // names
  at += 4 * joints + 40 * joints + 4 * 9 + 4;                      // parents, rest, legs, fps
  at += 4;                                                         // frame count
  return at + 40 * (static_cast<size_t>(frame) * joints + joint);
}

// Writes the cycle's fps (stored just before the frame count and the locals).
void put_fps(Bytes& b, float fps) { put_f32(b, local_offset(b, 0, 0) - 8, fps); }

// The frozen asset with one local transform component replaced (component
// 0..9 as above), resealed.
Bytes with_local(int frame, int joint, int component, float value) {
  Bytes b = frozen_bytes();
  EXPECT_GT(b.size(), kAssetHeaderSize);
  put_f32(b, local_offset(b, frame, joint) + 4 * component, value);
  reseal(b);
  return b;
}

// Byte offset of root frame `i` (x, z, yaw: 3 floats).
size_t root_offset(const Bytes& b, int i) {
  const uint32_t joints = get_u32(b, kAssetHeaderSize);
  const size_t locals = local_offset(b, 0, 0);
  const uint32_t frames = get_u32(b, locals - 4);
  return locals + 40 * static_cast<size_t>(frames) * joints + 12 * static_cast<size_t>(i);
}

void expect_rejected(const Bytes& b, const std::string& why) {
  auto r = read_motion_asset(b, "fuzz.gait");
  ASSERT_FALSE(r.ok()) << "loaded an asset on which the Controller produces NaN";
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << r.status().to_string();
  EXPECT_NE(r.status().message().find("fuzz.gait: asset content is invalid: " + why),
            std::string::npos)
      << r.status().message();
}

const char kBadPose[] = "cycle poses must be finite, within 10 km of the root";
const char kBadRoot[] = "cycle root trajectory is not finite or beyond 10 km";

// Finding 1 (gait_fuzz_asset, "bad ik residual" / "non-finite model pose" /
// "non-finite lock position"). read_motion_asset() accepted any finite float
// in a cycle's local transforms and root trajectory, so assets whose numbers
// are finite but absurd loaded; the Controller on them then put NaN in its
// pose, foot locks and IK residual (FK and IK overflowed float), breaking
// "no NaN ever reaches the outputs". Every input below was checked to do
// that before the fix. Now MotionAsset::prepare() refuses model-space
// transforms that are not finite, lie beyond 10 km or have a rotation far
// from unit length, and Cycle::validate() refuses a root trajectory beyond
// 10 km, so the loader answers kCorrupt.

TEST(FuzzRegressionAsset, HugeScaleOnTheHips) {
  // The fuzzer's own input, minimized to the one float that matters.
  expect_rejected(with_local(3, 0, 8, 1.7014118e38f), kBadPose);  // frame 3 hips scale.y
}

TEST(FuzzRegressionAsset, HugeKneeRotationQuaternion) {
  // Found on the CMU asset (RightLeg); the same edit on the frozen file.
  expect_rejected(with_local(3, 6, 6, 6.3637394e37f), kBadPose);  // right_lower rotation.w
}

TEST(FuzzRegressionAsset, ScaleAndOffsetThatOverflowDownTheLeg) {
  Bytes b = frozen_bytes();
  put_f32(b, local_offset(b, 3, 1) + 4 * 9, 9.3541368e10f);  // left_upper scale.z
  put_f32(b, local_offset(b, 3, 2) + 4 * 2, 3.9365517e30f);  // left_lower translation.z
  reseal(b);
  expect_rejected(b, kBadPose);
}

TEST(FuzzRegressionAsset, ScalesWhoseProductOverflows) {
  // 1e20 is finite; the product of two of them along the chain is not.
  Bytes b = frozen_bytes();
  for (int k = 7; k < 10; ++k) put_f32(b, local_offset(b, 3, 1) + 4 * k, 1e20f);
  put_f32(b, local_offset(b, 3, 2) + 4 * 7, 1e20f);
  reseal(b);
  expect_rejected(b, kBadPose);
}

TEST(FuzzRegressionAsset, ZeroScaleAboveAHugeOne) {
  // Found on the CMU asset after the first fix: LeftUpLeg scale.x = 0 and
  // LeftFoot scale.x = 1e38. Their product, the foot's model scale, is 0,
  // which passed a bound on model-space transforms alone; the IK still went
  // NaN. Local transforms are now bounded too (scales 0.001..1000).
  Bytes b = frozen_bytes();
  put_f32(b, local_offset(b, 3, 1) + 4 * 7, 0.0f);         // left_upper scale.x
  put_f32(b, local_offset(b, 3, 3) + 4 * 7, 1.0169113e38f);  // left_foot scale.x
  reseal(b);
  expect_rejected(b, kBadPose);
}

TEST(FuzzRegressionAsset, RootTrajectoryFarAway) {
  // Found on the CMU asset (root frame 6 z = 7.6e31); frame 4 of the frozen file.
  Bytes b = frozen_bytes();
  put_f32(b, root_offset(b, 4) + 4, 7.5556e31f);
  reseal(b);
  expect_rejected(b, kBadRoot);
}

// Byte offset of the parameter box (4 axes of min f32, max f32, count i32).
size_t box_offset(const Bytes& b) {
  const uint32_t frames = get_u32(b, local_offset(b, 0, 0) - 4);
  // root frames, phases, settings
  return root_offset(b, 0) + 12 * (frames + 1) + 2 * frames + 4 * 10;
}

// Finding 6 (gait_fuzz_asset: "bad ik residual after create", inf). The
// settings' foot capsule radius was 1.1e36 (a fraction of the leg length);
// the run-time clearance between the legs (keep_legs_apart) pushed the
// swinging foot by the capsules' "overlap" to infinity. Radii are now at
// most 0.5 of the leg, and a push is at most 10 cm a pass.
TEST(FuzzRegressionAsset, AbsurdCapsuleRadius) {
  Bytes b = frozen_bytes();
  put_f32(b, box_offset(b) - 4 * 10 + 4 * 6, 1.1433e36f);  // settings foot_radius
  reseal(b);
  expect_rejected(b, "capsule radii must be at most 0.5 (of the leg length)");
}

void put_i32(Bytes& b, size_t at, int32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<uint8_t>(static_cast<uint32_t>(v) >> (8 * k));
}

// Loads `b`, and ticks a Controller on it through a walk, a turn and a stop:
// every tick succeeds and every output stays finite.
void expect_loads_and_runs(const Bytes& b) {
  auto asset = read_motion_asset(b, "fuzz.gait");
  ASSERT_TRUE(asset.ok()) << asset.status().to_string();
  auto index = ParamIndex::build(*asset);
  ASSERT_TRUE(index.ok()) << index.status().to_string();
  auto c = Controller::create(*index);
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  const float ticks[][4] = {{0.1f, 0.0f, 1.2f, 0.0f}, {0.25f, 0.8f, 0.8f, 0.8f},
                            {0.5f, 0.0f, 0.0f, 0.8f}};
  for (const auto& t : ticks) {
    ASSERT_TRUE((*c)->tick(t[0], Vec2(t[1], t[2]), t[3]).ok());
    for (const Transform& m : (*c)->model_pose()) {
      EXPECT_TRUE(is_finite(m.translation) && is_finite(m.scale));
      EXPECT_TRUE(std::isfinite(m.rotation.w) && std::isfinite(m.rotation.x) &&
                  std::isfinite(m.rotation.y) && std::isfinite(m.rotation.z));
    }
    EXPECT_TRUE(is_finite((*c)->root_transform().translation));
    for (Side s : {Side::kLeft, Side::kRight}) {
      EXPECT_TRUE(is_finite((*c)->foot(s).ankle_position));
      EXPECT_TRUE(std::isfinite((*c)->foot(s).ik_residual));
    }
  }
}

// Finding 2 (gait_fuzz_asset: AddressSanitizer heap-buffer-overflow, a read
// in QualitySample::valid() from Controller::update_target()). The first
// box.grid_count() samples of a baked asset are its grid (ParamBox), and
// the Controller reads a matched sample's grid neighbours by grid index.
// Nothing guarantees a loaded asset has that many samples (MotionAsset::
// create() accepts any box, which the ParamIndex tests rely on), so a box of
// 3 x 2 x 1 x 100 = 600 points over the file's 7 samples loaded and the
// first tick read past the end of the samples. The Controller now uses grid
// neighbours only when the samples hold the whole grid. (Without the fix
// this test fails under ASan, as in scripts/sanitizers.sh; a plain build
// reads stray memory silently.)
TEST(FuzzRegressionAsset, BoxWithMoreGridPointsThanSamples) {
  Bytes b = frozen_bytes();
  put_i32(b, box_offset(b) + 12 * 3 + 8, 100);  // cadence count 1 -> 100
  reseal(b);
  expect_loads_and_runs(b);
}

// Finding 3 (UndefinedBehaviorSanitizer: signed integer overflow in
// ParamBox::grid_count(), called by Controller::update_target()). Each axis
// count may be up to 100000, so their product overflowed int. The
// Controller now computes it without integer overflow.
TEST(FuzzRegressionAsset, BoxWhoseGridCountOverflowsInt) {
  Bytes b = frozen_bytes();
  for (int axis = 0; axis < 4; ++axis) put_i32(b, box_offset(b) + 12 * axis + 8, 100000);
  reseal(b);
  expect_loads_and_runs(b);
}

TEST(FuzzRegressionAsset, BoxWhoseGridCountWrapsToZeroIn64Bits) {
  // 65536^4 = 2^64: a 64-bit product would wrap to 0.
  Bytes b = frozen_bytes();
  for (int axis = 0; axis < 4; ++axis) put_i32(b, box_offset(b) + 12 * axis + 8, 65536);
  reseal(b);
  expect_loads_and_runs(b);
}

// Finding 4 (gait_fuzz_asset: libFuzzer timeout in advance_path()). The
// loader accepted any finite, positive fps; at fps = 1.5e20 a tick advanced
// the cycle by ~1e18 frames, and advance_path()'s per-cycle loop ran for
// ever (u1 -= N no longer changed u1). Cycle::validate() now requires fps in
// [1, 1000] (the lower bound: the next finding).
TEST(FuzzRegressionAsset, AbsurdFrameRate) {
  Bytes b = frozen_bytes();
  put_fps(b, 1.4979e20f);
  reseal(b);
  expect_rejected(b, "cycle fps must be in [1, 1000]");
}

// Finding 12 (gait_fuzz_asset: "non-finite deformation parameters after
// tick"). The loader accepted any fps in (0, 1000]; at fps = 2.2e-38
// the cycle's duration (frame_count / fps) is infinite, and the Controller's
// turn per cycle became NaN on the first tick (fps 1e-10 and 1e-30 did the
// same on the fuzzer's asset; 1e-3 walked). Refused at load now.
TEST(FuzzRegressionAsset, TinyFrameRate) {
  Bytes b = frozen_bytes();
  for (float fps : {2.2040519e-38f, 1e-30f, 0.5f}) {
    put_fps(b, fps);
    reseal(b);
    expect_rejected(b, "cycle fps must be in [1, 1000]");
  }
  put_fps(b, 1.0f);  // the bound itself loads and walks
  reseal(b);
  expect_loads_and_runs(b);
}

// Finding 5 (found while fixing finding 4, then covered by gait_fuzz_
// controller's fuzzed desc timing). The same loop, and the substep count
// ceil(dt / max_substep) (a float-to-int conversion that overflows), were
// unbounded for settings create() accepted: max_substep = max_tick = 1e30
// and tick(1e30, ...) never returned; max_substep = 1e-30 overflowed the
// cast. create() now requires max_substep in [0.001, 1] s and max_tick
// <= 10 s, so a tick is bounded work.
TEST(FuzzRegressionController, TimingSettingsThatMakeATickUnboundedAreRefused) {
  auto asset = read_motion_asset(frozen_bytes(), "asset_v2_small.gait");
  ASSERT_TRUE(asset.ok()) << asset.status().to_string();
  auto index = ParamIndex::build(*asset);
  ASSERT_TRUE(index.ok()) << index.status().to_string();
  auto refused = [&](float substep, float tick) {
    ControllerSettings s;
    s.max_substep = substep;
    s.max_tick = tick;
    auto c = Controller::create(*index, s);
    if (c.ok()) return false;
    EXPECT_EQ(c.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(c.status().message().find("max_substep must be 0.001..1 s and max_tick <= 10 s"),
              std::string::npos)
        << c.status().message();
    return true;
  };
  EXPECT_TRUE(refused(1e30f, 1e30f));
  EXPECT_TRUE(refused(1e-30f, 0.5f));
  EXPECT_TRUE(refused(1.0f / 60.0f, 11.0f));
  EXPECT_TRUE(refused(2.0f, 0.5f));
  // The bounds themselves are fine, and the largest tick is bounded work.
  EXPECT_FALSE(refused(1e-3f, 0.5f));
  EXPECT_FALSE(refused(1.0f, 10.0f));
  ControllerSettings s;
  s.max_substep = 1e-3f;
  s.max_tick = 10.0f;
  auto c = Controller::create(*index, s);
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  TickReport report;
  ASSERT_TRUE((*c)->tick(1e30f, Vec2(0.0f, 1.0f), 0.0f, &report).ok());
  EXPECT_TRUE(report.clamped);
  EXPECT_EQ(report.substeps, 10000);
  EXPECT_TRUE(is_finite((*c)->root_transform().translation));
}

TEST(FuzzRegressionAsset, FrozenAssetStillLoadsAndRunsFinite) {
  // The checks must not refuse real content: the frozen file (whose knee
  // rotations are deliberately not quite unit length) loads and runs.
  expect_loads_and_runs(frozen_bytes());
}

}  // namespace
}  // namespace gait
