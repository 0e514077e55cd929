// The quality of deformations on every clip.
#include <gtest/gtest.h>

#include "clip_cases.h"
#include "gait/runtime/motion_asset.h"
#include "gait/runtime/quality.h"

namespace gait {
namespace {

using test::ClipCase;

class Quality : public testing::TestWithParam<ClipCase> {
 protected:
  void SetUp() override {
    if (!GetParam().file.empty() && test::data_dir().empty()) {
      if (test::under_ci()) FAIL() << "test data is required under CI=true";
      GTEST_SKIP() << "test data not found";
    }
    Result<CycleAnalysis> a = test::analyze_case(GetParam());
    ASSERT_TRUE(a.ok()) << a.status().to_string();
    Result<std::shared_ptr<const MotionAsset>> p = MotionAsset::prepare(a->cycle, {});
    ASSERT_TRUE(p.ok()) << p.status().to_string();
    asset_ = *p;
  }
  std::shared_ptr<const MotionAsset> asset_;
};

TEST_P(Quality, ZeroDeformationKeepsTheSource) {
  const QualitySample q = evaluate_quality(*asset_, DeformParams{});
  EXPECT_TRUE(q.valid()) << discard_reason_name(q.reason) << " ik " << q.ik_error << " jump "
                         << q.joint_jump << " sep " << q.min_separation;
  EXPECT_EQ(q.ik_error, 0.0f);
  EXPECT_EQ(q.quality, 1.0f);
  EXPECT_LT(q.planted_drift, 1e-3f);
}

TEST_P(Quality, TwoAndAHalfTimesTheStrideIsOutOfReach) {
  const QualitySample q = evaluate_quality(*asset_, DeformParams{0.0f, 2.5f, 0.0f, 1.0f});
  EXPECT_EQ(q.reason, DiscardReason::kIk);
  EXPECT_EQ(q.quality, 0.0f);
  EXPECT_GT(q.ik_error, asset_->settings().max_ik_error);
}

TEST_P(Quality, SidewaysFacingWhileTurningCollides) {
  // Facing 90 degrees off the path while it turns crosses the legs: most of
  // these are discarded. IK is judged before collision, and on the built-in
  // walker and CesiumMan the feet run out of reach first; with the IK
  // thresholds lifted, the capsules catch the crossing on every clip.
  Result<CycleAnalysis> a = test::analyze_case(GetParam());
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  QualitySettings no_ik;
  no_ik.max_ik_error = 1e9f;
  no_ik.max_planted_drift = 1e9f;
  Result<std::shared_ptr<const MotionAsset>> lifted = MotionAsset::prepare(a->cycle, no_ik);
  ASSERT_TRUE(lifted.ok()) << lifted.status().to_string();
  int collisions = 0, invalid = 0, lifted_collisions = 0;
  for (float turn : {-kPi, -kPi / 2, kPi / 2, kPi})
    for (float facing : {-kPi / 2, kPi / 2}) {
      const DeformParams p{turn, 0.6f, facing, 1.0f};
      const QualitySample q = evaluate_quality(*asset_, p);
      invalid += !q.valid();
      collisions += q.reason == DiscardReason::kCollision;
      lifted_collisions += evaluate_quality(**lifted, p).reason == DiscardReason::kCollision;
    }
  EXPECT_GE(invalid, 6);
  EXPECT_GE(lifted_collisions, 3);  // of 8; measured 3 on CesiumMan, more on the others
  // On the CMU walks the capsules are what discards some even with IK on.
  if (GetParam().name.starts_with("cmu")) EXPECT_GT(collisions, 0);
}

TEST_P(Quality, InjectedKneeFlipIsCaughtByContinuity) {
  QualityTrace trace;
  const QualitySample q = evaluate_quality(*asset_, DeformParams{}, &trace);
  ASSERT_TRUE(q.valid());
  const float clean = continuity_excess(*asset_, trace);
  EXPECT_LE(clean, asset_->settings().max_joint_jump);
  // Mirror the right knee through the hip-ankle line on the frame where it
  // is bent most: an IK flip.
  const int s = static_cast<int>(Side::kRight);
  auto bend = [&](const LegFrame& f) {
    const Vec3 axis = glm::normalize(f.ankle[s] - f.hip[s]);
    const Vec3 k = f.knee[s] - f.hip[s];
    return glm::length(k - axis * glm::dot(k, axis));
  };
  size_t most = 0;
  for (size_t i = 1; i < trace.frames.size(); ++i)
    if (bend(trace.frames[i]) > bend(trace.frames[most])) most = i;
  LegFrame& f = trace.frames[most];
  const Vec3 axis = glm::normalize(f.ankle[s] - f.hip[s]);
  const Vec3 k = f.knee[s] - f.hip[s];
  const Vec3 along = axis * glm::dot(k, axis);
  f.knee[s] = f.hip[s] + along - (k - along);
  EXPECT_GT(continuity_excess(*asset_, trace), asset_->settings().max_joint_jump);
}

TEST_P(Quality, PlantedFeetDoNotDriftInValidSamples) {
  // A sweep around the neutral deformation: every valid sample keeps its
  // Supporting feet within 1 mm of their locks, measured on the repaired legs.
  int valid = 0;
  for (float turn : {-0.8f, -0.3f, 0.0f, 0.3f, 0.8f})
    for (float stride : {0.3f, 0.7f, 1.0f, 1.2f})
      for (float facing : {-0.2f, 0.0f, 0.2f}) {
        QualityTrace trace;
        const QualitySample q =
            evaluate_quality(*asset_, DeformParams{turn, stride, facing, 1.0f}, &trace);
        if (!q.valid()) continue;
        ++valid;
        for (const LegFrame& f : trace.frames)
          for (int s = 0; s < kSideCount; ++s)
            if (f.phase[s] == FootPhase::kSupporting)
              ASSERT_LT(glm::length(f.ankle[s] - f.lock[s]), 1e-3f)
                  << "turn " << turn << " stride " << stride << " facing " << facing;
      }
  EXPECT_GT(valid, 5);
}

TEST_P(Quality, OutcomeFollowsTheParameters) {
  const Cycle& c = asset_->cycle();
  const float v0 = c.cycle_length() / c.duration();
  const Outcome o = outcome_of(c, DeformParams{0.0f, 0.8f, 0.0f, 1.25f});
  EXPECT_NEAR(o.speed_along, 0.8f * 1.25f * v0, 0.03f * v0);
  EXPECT_NEAR(o.turn_rate, 0.0f, 1e-6f);
  const Outcome t = outcome_of(c, DeformParams{1.0f, 1.0f, 0.0f, 1.0f});
  EXPECT_NEAR(t.turn_rate, 1.0f / c.duration(), 1e-4f);
  const Outcome side = outcome_of(c, DeformParams{0.0f, 1.0f, kPi / 2, 1.0f});
  EXPECT_NEAR(side.speed_along, 0.0f, 0.1f * v0);
  EXPECT_NEAR(std::abs(side.speed_across), v0, 0.1f * v0);
}

INSTANTIATE_TEST_SUITE_P(Clips, Quality, testing::ValuesIn(test::walking_clips()),
                         test::clip_case_name);

}  // namespace
}  // namespace gait
