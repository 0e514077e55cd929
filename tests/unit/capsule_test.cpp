#include "gait/runtime/capsule.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace gait {
namespace {

// Reference distance in double: for a fixed s the best t is the clamped
// projection, and the remaining distance is convex in s, so a ternary search
// finds the minimum. Independent of the library's case analysis.
double brute_force_distance(const Vec3& p1, const Vec3& q1, const Vec3& p2,
                            const Vec3& q2) {
  const glm::dvec3 a(p1), d1(glm::dvec3(q1) - glm::dvec3(p1)), b(p2),
      d2(glm::dvec3(q2) - glm::dvec3(p2));
  const double e = glm::dot(d2, d2);
  const auto best_for = [&](double s) {
    const glm::dvec3 p = a + d1 * s;
    const double t =
        e > 0.0 ? std::clamp(glm::dot(p - b, d2) / e, 0.0, 1.0) : 0.0;
    return glm::length(p - (b + d2 * t));
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (best_for(m1) <= best_for(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return std::min({best_for(0.5 * (lo + hi)), best_for(0.0), best_for(1.0)});
}

void expect_consistent(const SegmentClosestPoints& cp, const Vec3& p1,
                       const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  EXPECT_GE(cp.s, 0.0f);
  EXPECT_LE(cp.s, 1.0f);
  EXPECT_GE(cp.t, 0.0f);
  EXPECT_LE(cp.t, 1.0f);
  EXPECT_LT(glm::length(cp.on_first - (p1 + (q1 - p1) * cp.s)), 1e-6f);
  EXPECT_LT(glm::length(cp.on_second - (p2 + (q2 - p2) * cp.t)), 1e-6f);
  EXPECT_NEAR(cp.distance_squared,
              glm::dot(cp.on_first - cp.on_second, cp.on_first - cp.on_second),
              1e-7f);
}

TEST(CapsuleSegments, ParallelSegments) {
  // Side by side, overlapping: 0.3 apart along the whole overlap.
  {
    const Vec3 p1(0, 0, 0), q1(1, 0, 0), p2(0.4f, 0.3f, 0), q2(1.6f, 0.3f, 0);
    const SegmentClosestPoints cp = closest_points_on_segments(p1, q1, p2, q2);
    expect_consistent(cp, p1, q1, p2, q2);
    EXPECT_NEAR(std::sqrt(cp.distance_squared), 0.3f, 1e-6f);
    EXPECT_GE(cp.on_first.x, 0.4f - 1e-6f);  // a point of the overlap
  }
  // Parallel, no overlap: the facing endpoints are closest.
  {
    const Vec3 p1(0, 0, 0), q1(1, 0, 0), p2(1.5f, 0.2f, 0), q2(2.5f, 0.2f, 0);
    const SegmentClosestPoints cp = closest_points_on_segments(p1, q1, p2, q2);
    expect_consistent(cp, p1, q1, p2, q2);
    EXPECT_NEAR(std::sqrt(cp.distance_squared), std::hypot(0.5f, 0.2f), 1e-6f);
    EXPECT_FLOAT_EQ(cp.s, 1.0f);
    EXPECT_FLOAT_EQ(cp.t, 0.0f);
  }
  // Antiparallel and collinear, with a gap.
  {
    const Vec3 p1(0, 0, 0), q1(0, 1, 0), p2(0, 3, 0), q2(0, 1.25f, 0);
    const SegmentClosestPoints cp = closest_points_on_segments(p1, q1, p2, q2);
    EXPECT_NEAR(std::sqrt(cp.distance_squared), 0.25f, 1e-6f);
  }
}

// Nearly parallel pairs are where the textbook routine loses precision; the
// segments converge toward one end, so the minimum is at an endpoint.
TEST(CapsuleSegments, NearlyParallelMatchesBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 300; ++i) {
    const Vec3 p1(u(rng), u(rng), u(rng));
    const Vec3 dir = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
    const Vec3 q1 = p1 + dir * 0.5f;
    const Vec3 off =
        0.1f * glm::normalize(glm::cross(dir, Vec3(0.3f, 1, 0.2f)));
    const float tilt = std::pow(10.0f, -1.0f - 5.0f * (u(rng) + 1.0f) / 2.0f);
    const Vec3 bent = glm::normalize(dir + tilt * glm::normalize(off));
    const Vec3 p2 = p1 + off + dir * (0.3f * u(rng));
    const Vec3 q2 = p2 + bent * 0.45f;
    const SegmentClosestPoints cp = closest_points_on_segments(p1, q1, p2, q2);
    expect_consistent(cp, p1, q1, p2, q2);
    EXPECT_NEAR(std::sqrt(cp.distance_squared),
                brute_force_distance(p1, q1, p2, q2), 2e-6)
        << "case " << i << " tilt " << tilt;
  }
}

TEST(CapsuleSegments, RandomSegmentsMatchBruteForce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p1(u(rng), u(rng), u(rng)), q1(u(rng), u(rng), u(rng));
    const Vec3 p2(u(rng), u(rng), u(rng)), q2(u(rng), u(rng), u(rng));
    const SegmentClosestPoints cp = closest_points_on_segments(p1, q1, p2, q2);
    expect_consistent(cp, p1, q1, p2, q2);
    EXPECT_NEAR(std::sqrt(cp.distance_squared),
                brute_force_distance(p1, q1, p2, q2), 2e-6)
        << "case " << i;
  }
}

TEST(CapsuleSegments, CrossingSegmentsTouch) {
  const Vec3 p1(-1, 0, 0), q1(1, 0, 0), p2(0, -1, 0), q2(0, 1, 0);
  const SegmentClosestPoints cp = closest_points_on_segments(p1, q1, p2, q2);
  EXPECT_NEAR(cp.distance_squared, 0.0f, 1e-12f);
  EXPECT_NEAR(cp.s, 0.5f, 1e-6f);
  EXPECT_NEAR(cp.t, 0.5f, 1e-6f);
  const Capsule x{p1, q1, 0.05f}, y{p2, q2, 0.07f};
  EXPECT_NEAR(capsule_separation(x, y), -0.12f, 1e-6f);  // full overlap depth
}

TEST(CapsuleSegments, EndpointToEndpoint) {
  const Vec3 p1(0, 0, 0), q1(1, 0, 0), p2(2, 1, 0), q2(3, 1, 0.5f);
  const SegmentClosestPoints cp = closest_points_on_segments(p1, q1, p2, q2);
  EXPECT_FLOAT_EQ(cp.s, 1.0f);
  EXPECT_FLOAT_EQ(cp.t, 0.0f);
  EXPECT_NEAR(std::sqrt(cp.distance_squared), std::sqrt(2.0f), 1e-6f);
  const Capsule x{p1, q1, 0.2f}, y{p2, q2, 0.3f};
  EXPECT_NEAR(capsule_separation(x, y), std::sqrt(2.0f) - 0.5f, 1e-6f);
}

TEST(CapsuleSegments, DegeneratePoints) {
  // Point against point.
  {
    const Vec3 a(1, 2, 3), b(1, 2, 4);
    const SegmentClosestPoints cp = closest_points_on_segments(a, a, b, b);
    EXPECT_NEAR(cp.distance_squared, 1.0f, 1e-6f);
    EXPECT_EQ(cp.on_first, a);
    EXPECT_EQ(cp.on_second, b);
  }
  // Point against a segment, and the segment against the point.
  {
    const Vec3 pt(0.5f, 0.4f, 0.0f), p(0, 0, 0), q(1, 0, 0);
    const SegmentClosestPoints a = closest_points_on_segments(pt, pt, p, q);
    EXPECT_NEAR(std::sqrt(a.distance_squared), 0.4f, 1e-6f);
    EXPECT_NEAR(a.t, 0.5f, 1e-6f);
    const SegmentClosestPoints b = closest_points_on_segments(p, q, pt, pt);
    EXPECT_NEAR(std::sqrt(b.distance_squared), 0.4f, 1e-6f);
    EXPECT_NEAR(b.s, 0.5f, 1e-6f);
    // Beyond the end: distance to the endpoint.
    const Vec3 far(2, 0, 1);
    EXPECT_NEAR(
        std::sqrt(closest_points_on_segments(far, far, p, q).distance_squared),
        std::sqrt(2.0f), 1e-6f);
  }
  // Two spheres (capsules of zero length).
  {
    const Capsule x{Vec3(0, 0, 0), Vec3(0, 0, 0), 0.1f};
    const Capsule y{Vec3(0.3f, 0, 0), Vec3(0.3f, 0, 0), 0.15f};
    EXPECT_NEAR(capsule_separation(x, y), 0.05f, 1e-6f);
  }
}

// Thigh, shin, foot capsules of a leg: hip -> knee -> ankle -> toe.
std::array<Capsule, 3> leg_capsules(Vec3 hip, Vec3 knee, Vec3 ankle, Vec3 toe,
                                    float radius) {
  return {Capsule{hip, knee, radius}, Capsule{knee, ankle, radius},
          Capsule{ankle, toe, radius}};
}

// Standing, facing +Z: the left leg is at +X. Hips 0.18 m apart.
std::array<Capsule, 3> standing_leg(float x, float radius = 0.06f) {
  return leg_capsules(Vec3(x, 0.9f, 0.0f), Vec3(x, 0.5f, 0.03f),
                      Vec3(x, 0.08f, 0.0f), Vec3(x, 0.02f, 0.15f), radius);
}

TEST(CapsuleLegs, LegsStandingApartDoNotTouch) {
  const auto left = standing_leg(0.09f), right = standing_leg(-0.09f);
  float sep = -1.0f;
  int li = -1, ri = -1;
  LegCollisionJob job;
  job.left = left;
  job.right = right;
  job.min_separation = &sep;
  job.left_index = &li;
  job.right_index = &ri;
  ASSERT_TRUE(job.run().ok());
  // Both legs lie in the planes x = +-0.09: 0.18 apart minus two radii.
  EXPECT_NEAR(sep, 0.18f - 2 * 0.06f, 1e-6f);
  EXPECT_GT(sep, 0.0f);
  EXPECT_TRUE(li >= 0 && li < 3 && ri >= 0 && ri < 3);
}

TEST(CapsuleLegs, LeftShinCrossingInFrontOfRightShinPenetrates) {
  // The left knee swings in and the shin crosses in front of the right shin,
  // the left foot landing beyond the right one.
  const auto left = leg_capsules(
      Vec3(0.09f, 0.9f, 0.0f), Vec3(0.05f, 0.5f, 0.06f),
      Vec3(-0.14f, 0.1f, 0.08f), Vec3(-0.16f, 0.03f, 0.22f), 0.06f);
  const auto right = standing_leg(-0.09f);
  float sep = 1.0f;
  int li = -1, ri = -1;
  LegCollisionJob job;
  job.left = left;
  job.right = right;
  job.min_separation = &sep;
  job.left_index = &li;
  job.right_index = &ri;
  ASSERT_TRUE(job.run().ok());
  EXPECT_LT(sep, -0.02f);
  EXPECT_EQ(li, 1);  // left shin...
  EXPECT_EQ(ri, 1);  // ...against the right shin is the deepest
  float deepest = std::numeric_limits<float>::infinity();
  for (const Capsule& l : left) {
    for (const Capsule& r : right) {
      deepest = std::min(deepest, capsule_separation(l, r));
    }
  }
  EXPECT_EQ(sep, deepest);
}

TEST(CapsuleLegs, TiesGoToLowestIndicesAndIndicesAreOptional) {
  const Capsule c{Vec3(0, 0, 0), Vec3(0, 1, 0), 0.1f};
  const Capsule east{Vec3(5, 0, 0), Vec3(5, 1, 0), 0.1f};
  const Capsule west{Vec3(-5, 0, 0), Vec3(-5, 1, 0), 0.1f};
  // left[1] overlaps right[1] and right[2] equally (-0.2); all else is apart.
  const std::array<Capsule, 2> left{east, c};
  const std::array<Capsule, 3> right{west, c, c};
  float sep = 0.0f;
  int li = -1, ri = -1;
  LegCollisionJob job;
  job.left = left;
  job.right = right;
  job.min_separation = &sep;
  job.left_index = &li;
  job.right_index = &ri;
  ASSERT_TRUE(job.run().ok());
  EXPECT_NEAR(sep, -0.2f, 1e-6f);
  EXPECT_EQ(li, 1);
  EXPECT_EQ(ri, 1);

  float sep_only = 0.0f;
  LegCollisionJob bare;
  bare.left = left;
  bare.right = right;
  bare.min_separation = &sep_only;
  ASSERT_TRUE(bare.run().ok());
  EXPECT_EQ(sep_only, sep);
}

class CapsuleLegsValidate : public ::testing::Test {
 protected:
  void SetUp() override {
    left_ = standing_leg(0.09f);
    right_ = standing_leg(-0.09f);
    job_.left = left_;
    job_.right = right_;
    job_.min_separation = &sep_;
    job_.left_index = &li_;
    job_.right_index = &ri_;
    ASSERT_TRUE(job_.validate().ok());
  }
  void expect_invalid(const std::string& what) {
    sep_ = 42.0f;
    li_ = ri_ = 7;
    const Status v = job_.validate();
    const Status st = job_.run();
    EXPECT_EQ(v.code(), StatusCode::kInvalidArgument) << v.to_string();
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << st.to_string();
    EXPECT_NE(st.message().find(what), std::string::npos) << st.to_string();
    EXPECT_EQ(sep_, 42.0f);
    EXPECT_EQ(li_, 7);
    EXPECT_EQ(ri_, 7);
  }
  std::array<Capsule, 3> left_, right_;
  LegCollisionJob job_;
  float sep_ = 0.0f;
  int li_ = 0, ri_ = 0;
};

TEST_F(CapsuleLegsValidate, NullMinSeparation) {
  job_.min_separation = nullptr;
  sep_ = 42.0f;
  const Status st = job_.run();
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("min_separation"), std::string::npos);
}
TEST_F(CapsuleLegsValidate, EmptyLeft) {
  job_.left = {};
  expect_invalid("left");
}
TEST_F(CapsuleLegsValidate, EmptyRight) {
  job_.right = {};
  expect_invalid("right");
}
TEST_F(CapsuleLegsValidate, NanEndpoint) {
  left_[2].b.y = std::numeric_limits<float>::quiet_NaN();
  expect_invalid("left[2]");
}
TEST_F(CapsuleLegsValidate, InfiniteRadius) {
  right_[0].radius = std::numeric_limits<float>::infinity();
  expect_invalid("right[0]");
}
TEST_F(CapsuleLegsValidate, NegativeRadius) {
  right_[1].radius = -0.01f;
  expect_invalid("right[1].radius");
}

}  // namespace
}  // namespace gait
