// Regression tests for what the fuzz harnesses (tests/fuzz/, issue #8) found.
// Each test is one finding: the input (built here from the frozen asset, so
// the test needs no fuzz build), what used to happen, and what must happen
// now. docs/errors.md lists the same inputs with their messages.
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
#include "gait/runtime/controller.h"
#include "gait/runtime/param_index.h"
#include "test_support.h"

namespace gait {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes frozen_bytes() {
  std::ifstream in(std::filesystem::path(GAIT_SOURCE_DIR) / "tests" / "data" /
                       "asset_v1_small.gait",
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

// The frozen asset with one local transform component replaced (component
// 0..9 as above), resealed.
Bytes with_local(int frame, int joint, int component, float value) {
  Bytes b = frozen_bytes();
  EXPECT_GT(b.size(), kAssetHeaderSize);
  put_f32(b, local_offset(b, frame, joint) + 4 * component, value);
  reseal(b);
  return b;
}

void expect_degenerate_pose_rejected(const Bytes& b) {
  auto r = read_motion_asset(b, "fuzz.gait");
  ASSERT_FALSE(r.ok()) << "loaded an asset whose poses overflow to NaN at run time";
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << r.status().to_string();
  EXPECT_NE(r.status().message().find("asset content is invalid: cycle poses must be finite"),
            std::string::npos)
      << r.status().message();
}

// Finding 1 (gait_fuzz_asset). read_motion_asset() accepted any finite float
// in a local transform, so an asset with a zero rotation, a huge scale or a
// huge translation loaded; the Controller over it then produced NaN poses
// (FK overflowed, glm::normalize of a zero quaternion), breaking its "no
// NaN ever reaches the outputs" promise. MotionAsset::prepare() now refuses
// model-space transforms that are not finite, lie beyond 10 km, or have a
// rotation far from unit length.
TEST(FuzzRegressionAsset, ZeroRotationQuaternionIsRejected) {
  Bytes b = frozen_bytes();
  const size_t at = local_offset(b, 2, 1);  // frame 2, left_upper
  for (int k = 3; k < 7; ++k) put_f32(b, at + 4 * k, 0.0f);
  reseal(b);
  expect_degenerate_pose_rejected(b);
}

TEST(FuzzRegressionAsset, HugeRotationQuaternionIsRejected) {
  expect_degenerate_pose_rejected(with_local(4, 7, 4, -1.34e8f));  // right_foot rotation.y
}

TEST(FuzzRegressionAsset, HugeScaleIsRejected) {
  expect_degenerate_pose_rejected(with_local(2, 0, 8, 1.7e38f));  // hips scale.y
}

TEST(FuzzRegressionAsset, ScaleThatOverflowsDownTheChainIsRejected) {
  // 1e20 is finite; its product with the children's offsets is not.
  Bytes b = frozen_bytes();
  for (int k = 7; k < 10; ++k) put_f32(b, local_offset(b, 3, 1) + 4 * k, 1e20f);
  put_f32(b, local_offset(b, 3, 2) + 4 * 7, 1e20f);
  reseal(b);
  expect_degenerate_pose_rejected(b);
}

TEST(FuzzRegressionAsset, HugeTranslationIsRejected) {
  expect_degenerate_pose_rejected(with_local(2, 0, 2, -2.0e8f));  // hips translation.z
}

TEST(FuzzRegressionAsset, FrozenAssetStillLoadsAndRunsFinite) {
  // The check must not refuse real content: the frozen file (whose knee
  // rotations are deliberately not quite unit length) loads, and a
  // controller on it stays finite through the same ticks the harness uses.
  auto asset = read_motion_asset(frozen_bytes(), "asset_v1_small.gait");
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
  }
}

}  // namespace
}  // namespace gait
