#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <vector>

#include "gait/core/clip.h"
#include "gait/core/fk.h"
#include "gait/core/math.h"
#include "gait/core/pose.h"
#include "gait/core/skeleton.h"

namespace gait {
namespace {

Skeleton chain3() {
  Skeleton s;
  s.names = {"root", "mid", "tip"};
  s.parents = {kNoJoint, 0, 1};
  s.rest.resize(3);
  s.rest[1].translation = Vec3(0, 1, 0);
  s.rest[2].translation = Vec3(0, 1, 0);
  return s;
}

TEST(Math, ComposeAndInverseRoundTrip) {
  Transform a;
  a.translation = Vec3(1, 2, 3);
  a.rotation = glm::angleAxis(0.7f, glm::normalize(Vec3(1, 2, 0.5f)));
  Transform b;
  b.translation = Vec3(-0.5f, 0.25f, 4);
  b.rotation = glm::angleAxis(-1.2f, Vec3(0, 1, 0));
  const Transform ab = a * b;
  const Transform back = inverse(a) * ab;
  EXPECT_NEAR(glm::length(back.translation - b.translation), 0.0f, 1e-5f);
  EXPECT_NEAR(std::abs(glm::dot(back.rotation, b.rotation)), 1.0f, 1e-5f);
  const Vec3 p(0.3f, -2, 1);
  EXPECT_NEAR(glm::length(transform_point(ab, p) -
                          transform_point(a, transform_point(b, p))), 0.0f, 1e-5f);
}

TEST(Math, YawConventionFacesPlusZ) {
  EXPECT_NEAR(yaw_of(Quat(1, 0, 0, 0)), 0.0f, 1e-6f);
  EXPECT_NEAR(yaw_of(yaw_rotation(0.5f)), 0.5f, 1e-6f);
  const Vec2 v = rotate_xz(Vec2(0, 1), kPi / 2);
  EXPECT_NEAR(v.x, 1.0f, 1e-6f);  // +Z turned by +90 deg about +Y is +X
  EXPECT_NEAR(v.y, 0.0f, 1e-6f);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-5f);
  EXPECT_NEAR(wrap_angle(-0.5f), -0.5f, 1e-6f);
}

// fmod_frames() skips the library call on the phases a tick passes; it must
// give std::fmod's bits everywhere (the run time's outputs are compared
// byte for byte across changes), and circular_span() must go forward, in
// [0, n] (n itself when `to` is a hair behind `from`: -1e-9 + n rounds to n).
TEST(Math, FmodFramesIsStdFmodBitForBit) {
  const float inf = std::numeric_limits<float>::infinity();
  const float n = 37.0f;
  std::vector<float> us = {0.0f, -0.0f, n, -n, 2.0f * n, -2.0f * n, std::nextafter(n, 0.0f),
                           std::nextafter(2.0f * n, 0.0f), std::nextafter(n, inf), 1e9f, -1e9f,
                           inf, -inf, std::numeric_limits<float>::quiet_NaN(), 1e-40f};
  for (int i = -400; i <= 400; ++i) us.push_back(i * 0.37f);
  for (float u : us) {
    const float want = std::fmod(u, n), got = fmod_frames(u, n);
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(got)) << u;
    } else {
      EXPECT_EQ(std::bit_cast<uint32_t>(got), std::bit_cast<uint32_t>(want)) << u;
    }
  }
  for (int i = -100; i <= 100; ++i) {
    const float d = circular_span(3.5f, 0.9f * i, n);
    EXPECT_GE(d, 0.0f) << i;
    EXPECT_LE(d, n) << i;
    EXPECT_NEAR(std::remainder(3.5f + d - 0.9f * i, n), 0.0f, 1e-4f) << i;
  }
  EXPECT_FLOAT_EQ(circular_span(30.0f, 2.0f, n), 9.0f);  // forward across the seam
  EXPECT_EQ(circular_span(5.0f, 5.0f, n), 0.0f);
  EXPECT_EQ(wrap_frames(-1.0f, n), 36.0f);
  EXPECT_EQ(wrap_frames(40.0f, n), 3.0f);
  EXPECT_EQ(wrap_frames(-1e-9f, n), n);  // the closed end
}

TEST(Fk, ChainBendsAboutParent) {
  Skeleton s = chain3();
  std::vector<Transform> local = s.rest;
  local[1].rotation = glm::angleAxis(kPi / 2, Vec3(0, 0, 1));  // bend the mid joint
  std::vector<Transform> model(3);
  ASSERT_TRUE(local_to_model(s, local, model).ok());
  // tip = mid position + rotate (0,1,0) by 90 deg about Z = (-1, 0, 0)
  EXPECT_NEAR(model[2].translation.x, -1.0f, 1e-5f);
  EXPECT_NEAR(model[2].translation.y, 1.0f, 1e-5f);
  std::vector<Mat4> mats(3);
  ASSERT_TRUE(local_to_model(s, local, mats).ok());
  EXPECT_NEAR(mats[2][3].x, -1.0f, 1e-5f);
  EXPECT_NEAR(mats[2][3].y, 1.0f, 1e-5f);
}

TEST(Fk, RejectsWrongSizes) {
  Skeleton s = chain3();
  std::vector<Transform> local(2), model(3);
  const Status st = local_to_model(s, local, model);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("3"), std::string::npos);
}

TEST(Skeleton, ValidateCatchesBadParentsAndDuplicates) {
  Skeleton s = chain3();
  EXPECT_TRUE(s.validate().ok());
  s.parents[1] = 2;
  EXPECT_FALSE(s.validate().ok());
  s = chain3();
  s.names[2] = "root";
  EXPECT_NE(s.validate().message().find("twice"), std::string::npos);
  EXPECT_EQ(chain3().find("tip"), 2);
  EXPECT_EQ(chain3().find("nope"), kNoJoint);
}

Clip two_frame_clip() {
  Clip c;
  c.fps = 10;
  c.frame_count = 2;
  c.joint_count = 1;
  c.locals.resize(2);
  c.locals[1].translation = Vec3(1, 0, 0);
  c.locals[1].rotation = glm::angleAxis(kPi / 2, Vec3(0, 1, 0));
  return c;
}

TEST(Clip, SampleInterpolatesAndClamps) {
  const Clip c = two_frame_clip();
  ASSERT_TRUE(c.validate().ok());
  Transform out;
  ASSERT_TRUE(c.sample(0.05f, std::span(&out, 1)).ok());
  EXPECT_NEAR(out.translation.x, 0.5f, 1e-5f);
  EXPECT_NEAR(yaw_of(out.rotation), kPi / 4, 1e-3f);
  ASSERT_TRUE(c.sample(5.0f, std::span(&out, 1)).ok());
  EXPECT_NEAR(out.translation.x, 1.0f, 1e-6f);
  ASSERT_TRUE(c.sample(-1.0f, std::span(&out, 1)).ok());
  EXPECT_NEAR(out.translation.x, 0.0f, 1e-6f);
}

TEST(Clip, SampleLoopsBackToFirstFrame) {
  const Clip c = two_frame_clip();
  Transform out;
  // Loop period = 2 frames = 0.2 s; t = 0.15 is halfway from frame 1 to frame 0.
  ASSERT_TRUE(c.sample(0.15f, std::span(&out, 1), ClipWrap::kLoop).ok());
  EXPECT_NEAR(out.translation.x, 0.5f, 1e-5f);
  ASSERT_TRUE(c.sample(-0.05f, std::span(&out, 1), ClipWrap::kLoop).ok());
  EXPECT_NEAR(out.translation.x, 0.5f, 1e-5f);
}

TEST(Clip, SampleRejectsBadInput) {
  const Clip c = two_frame_clip();
  Transform out[2];
  EXPECT_EQ(c.sample(0.0f, std::span(out, 2)).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c.sample(NAN, std::span(out, 1)).code(), StatusCode::kInvalidArgument);
  Clip bad = c;
  bad.locals.pop_back();
  EXPECT_FALSE(bad.validate().ok());
}

TEST(Pose, RestFillsModelSpace) {
  const Pose p = Pose::rest(chain3());
  EXPECT_NEAR(p.model[2].translation.y, 2.0f, 1e-6f);
}

}  // namespace
}  // namespace gait
