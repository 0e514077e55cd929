// The graded quality of a deformation on the built-in walker: each term is 1
// at the source cycle, falls toward its failure edge and is 0 at its discard;
// cadence is judged (the timing term); valid samples spread over [0, 1]
// instead of sitting at 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "gait/offline/builtin_walker.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/runtime/motion_asset.h"
#include "gait/runtime/quality.h"

namespace gait {
namespace {

std::shared_ptr<const MotionAsset> walker_asset(const QualitySettings& settings = {}) {
  const Character c = builtin_character();
  const Result<LegMap> legs = detect_leg_map(c.skeleton);
  EXPECT_TRUE(legs.ok()) << legs.status().to_string();
  if (!legs.ok()) return nullptr;
  const Result<CycleAnalysis> a = analyze_cycle(c, *legs);
  EXPECT_TRUE(a.ok()) << a.status().to_string();
  if (!a.ok()) return nullptr;
  auto asset = MotionAsset::prepare(a->cycle, settings);
  EXPECT_TRUE(asset.ok()) << asset.status().to_string();
  return asset.ok() ? *asset : nullptr;
}

const std::shared_ptr<const MotionAsset>& walker() {
  static const std::shared_ptr<const MotionAsset> asset = walker_asset();
  return asset;
}

TEST(QualityTerms, TheSourceCycleScoresOneOnEveryTerm) {
  ASSERT_TRUE(walker());
  const QualitySample q = evaluate_quality(*walker(), DeformParams{});
  ASSERT_TRUE(q.valid()) << discard_reason_name(q.reason);
  EXPECT_EQ(q.terms.reach, 1.0f);
  EXPECT_EQ(q.terms.continuity, 1.0f);
  EXPECT_EQ(q.terms.clearance, 1.0f);
  EXPECT_EQ(q.terms.timing, 1.0f);
  EXPECT_EQ(q.quality, 1.0f);
  EXPECT_FLOAT_EQ(q.joint_speed_ratio, 1.0f);
  EXPECT_FLOAT_EQ(q.swing_speed_ratio, 1.0f);
  EXPECT_TRUE(walker()->quality_reference().measured);
  EXPECT_GT(walker()->quality_reference().ik_margin, 0.0f);
}

TEST(QualityTerms, CadenceAwayFromOneLowersTheQuality) {
  // The same deformation played faster or slower: the legs turn at c times
  // the source's speeds, so the timing term is 1 - w^5 of the share
  // w = |ln c| / ln(max ratio) of the way to its edge, and the quality falls
  // on both sides of 1.
  ASSERT_TRUE(walker());
  const float max_ratio = walker()->settings().max_timing_ratio;
  float last_fast = 1.0f, last_slow = 1.0f;
  for (float step : {0.1f, 0.25f, 0.4f, 0.8f}) {
    for (float c : {1.0f + step, 1.0f / (1.0f + step)}) {
      const QualitySample q = evaluate_quality(*walker(), DeformParams{0.0f, 1.0f, 0.0f, c});
      ASSERT_TRUE(q.valid()) << "cadence " << c;
      const float w = std::abs(std::log(c)) / std::log(max_ratio);
      EXPECT_NEAR(q.terms.timing, 1.0f - std::pow(w, 5.0f), 2e-3f) << "cadence " << c;
      EXPECT_LE(q.quality, q.terms.timing + 1e-6f) << "cadence " << c;
      float& last = c > 1.0f ? last_fast : last_slow;
      EXPECT_LT(q.quality, last) << "cadence " << c << ": quality does not fall";
      last = q.quality;
    }
  }
  EXPECT_LT(last_fast, 0.6f);
  EXPECT_LT(last_slow, 0.6f);
}

TEST(QualityTerms, TimingIsZeroAtTheMaxRatio) {
  ASSERT_TRUE(walker());
  const float r = walker()->settings().max_timing_ratio;
  for (float c : {r, 1.0f / r, 1.2f * r}) {
    const QualitySample q = evaluate_quality(*walker(), DeformParams{0.0f, 1.0f, 0.0f, c});
    ASSERT_TRUE(q.valid()) << "cadence " << c;  // timing discards nothing
    EXPECT_NEAR(q.terms.timing, 0.0f, 2e-3f) << "cadence " << c;
    EXPECT_NEAR(q.quality, 0.0f, 2e-3f) << "cadence " << c;
  }
}

TEST(QualityTerms, ValidSamplesSpreadInsteadOfSittingAtOne) {
  // A sweep over the default box's cadences and the strides and turns the
  // walker walks.
  ASSERT_TRUE(walker());
  std::vector<float> valid;
  for (float turn : {-0.5f, -0.25f, 0.0f, 0.25f, 0.5f})
    for (float stride : {0.5f, 0.7f, 0.9f, 1.0f})
      for (float facing : {-0.2f, 0.0f, 0.2f})
        for (float cadence : {0.6f, 0.8f, 1.0f, 1.2f, 1.6f}) {
          const QualitySample q =
              evaluate_quality(*walker(), DeformParams{turn, stride, facing, cadence});
          ASSERT_GE(q.quality, 0.0f);
          ASSERT_LE(q.quality, 1.0f);
          if (q.valid()) valid.push_back(q.quality);
        }
  ASSERT_GE(valid.size(), 20u);
  const auto at_one = std::count(valid.begin(), valid.end(), 1.0f);
  EXPECT_LE(at_one, 1) << "of " << valid.size() << " valid samples";  // only the source itself
  std::sort(valid.begin(), valid.end());
  const float low = valid[valid.size() / 10], high = valid[valid.size() * 9 / 10];
  EXPECT_GT(high - low, 0.3f) << "the 10th to 90th percentile of valid quality";
}

TEST(QualityTerms, EachDiscardIsTheZeroOfItsTerm) {
  ASSERT_TRUE(walker());
  const QualitySample far = evaluate_quality(*walker(), DeformParams{0.0f, 2.5f, 0.0f, 1.0f});
  ASSERT_EQ(far.reason, DiscardReason::kIk);
  EXPECT_EQ(far.terms.reach, 0.0f);
  EXPECT_EQ(far.quality, 0.0f);
  EXPECT_LT(far.ik_margin, 0.0f);  // the goal is out of reach
  int collisions = 0;
  for (float turn : {-kPi, kPi})
    for (float facing : {-kPi / 2, kPi / 2}) {
      const QualitySample q =
          evaluate_quality(*walker(), DeformParams{turn, 0.6f, facing, 1.0f});
      if (q.reason != DiscardReason::kCollision) continue;
      ++collisions;
      EXPECT_EQ(q.terms.clearance, 0.0f);
      EXPECT_LT(q.min_separation, 0.0f);
    }
  const QualitySample bad = evaluate_quality(*walker(), DeformParams{0.0f, -1.0f, 0.0f, 1.0f});
  EXPECT_FALSE(bad.valid());
  EXPECT_EQ(bad.terms.lowest(), 0.0f);
  // A lifted IK so that the legs cross and the capsules judge: see
  // Quality.SidewaysFacingWhileTurningCollides for why it is needed here.
  QualitySettings no_ik;
  no_ik.max_ik_error = 1e9f;
  no_ik.max_planted_drift = 1e9f;
  const auto lifted = walker_asset(no_ik);
  ASSERT_TRUE(lifted);
  for (float turn : {-kPi, -kPi / 2, kPi / 2, kPi})
    for (float facing : {-kPi / 2, kPi / 2}) {
      const QualitySample q = evaluate_quality(*lifted, DeformParams{turn, 0.6f, facing, 1.0f});
      if (q.reason != DiscardReason::kCollision) continue;
      ++collisions;
      EXPECT_EQ(q.terms.clearance, 0.0f);
    }
  EXPECT_GT(collisions, 0);
}

TEST(QualityTerms, ReachFallsAsTheStrideGrowsTowardItsEdge) {
  ASSERT_TRUE(walker());
  float last = 2.0f;
  // (From 1: the term is flat at the source, 1 - w^5.)
  for (float stride : {1.0f, 1.1f, 1.2f}) {
    const QualitySample q = evaluate_quality(*walker(), DeformParams{0.0f, stride, 0.0f, 1.0f});
    EXPECT_LT(q.terms.reach, last) << "stride " << stride;
    EXPECT_LE(q.quality, q.terms.reach) << "stride " << stride;
    last = q.terms.reach;
  }
  EXPECT_LT(last, 1.0f);
}

TEST(QualityTerms, QualityIsTheLowestTerm) {
  ASSERT_TRUE(walker());
  int valid = 0;
  for (float turn : {-0.3f, 0.0f, 0.4f})
    for (float stride : {0.6f, 0.9f}) {
      const QualitySample q =
          evaluate_quality(*walker(), DeformParams{turn, stride, 0.1f, 1.1f});
      if (!q.valid()) continue;
      ++valid;
      EXPECT_EQ(q.quality, q.terms.lowest());
      EXPECT_EQ(q.quality, std::min({q.terms.reach, q.terms.continuity, q.terms.clearance,
                                     q.terms.timing}));
    }
  EXPECT_GE(valid, 3);
}

TEST(QualityTerms, AZeroThresholdStillScoresTheSourceOne) {
  // No IK error allowed at all: the source (whose IK reaches every goal)
  // scores 1 instead of 0.
  QualitySettings strict;
  strict.max_ik_error = 0.0f;
  const auto asset = walker_asset(strict);
  ASSERT_TRUE(asset);
  const QualitySample q = evaluate_quality(*asset, DeformParams{});
  ASSERT_TRUE(q.valid()) << discard_reason_name(q.reason);
  EXPECT_EQ(q.ik_error, 0.0f);
  EXPECT_EQ(q.terms.reach, 1.0f);
  EXPECT_EQ(q.quality, 1.0f);
}

TEST(QualityTerms, MaxTimingRatioIsValidated) {
  Result<CycleAnalysis> a = [] {
    const Character c = builtin_character();
    return analyze_cycle(c, *detect_leg_map(c.skeleton));
  }();
  ASSERT_TRUE(a.ok());
  for (float bad : {1.0f, 0.5f, 101.0f}) {
    QualitySettings s;
    s.max_timing_ratio = bad;
    EXPECT_EQ(MotionAsset::prepare(a->cycle, s).status().code(), StatusCode::kOutOfRange) << bad;
  }
  QualitySettings nan;
  nan.max_timing_ratio = std::nanf("");
  EXPECT_EQ(MotionAsset::prepare(a->cycle, nan).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gait
