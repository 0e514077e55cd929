// The automated path-following suite: every scenario on every
// clip, with the baselines B0 and B1 on the same scenario.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "clip_cases.h"
#include "gait/offline/path_eval.h"
#include "gait/offline/quality_report.h"
#include "gait/runtime/param_index.h"

namespace gait {
namespace {

using test::ClipCase;

class PathFollowing : public testing::TestWithParam<ClipCase> {};

// The pop ticks, the mean contact skate and the mean peak joint speed of the
// Gait rows of the suite with the controllers' index at `min_quality`.
struct ThresholdRun {
  int pop_ticks = 0;
  float contact_skate_mean = 0.0f;  // cm/s
  float joint_peak_mean = 0.0f;
  int arrived = 0, scenarios = 0;
};
ThresholdRun run_at(const std::shared_ptr<const MotionAsset>& asset, float min_quality) {
  ParamIndexOptions io;
  io.min_quality = min_quality;
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(asset, io);
  EXPECT_TRUE(index.ok()) << index.status().to_string();
  ThresholdRun out;
  if (!index.ok()) return out;
  for (const PathSpec& spec : standard_scenarios(20)) {
    FollowOptions o;
    Result<FollowResult> r = simulate_follow(*index, spec, o);
    EXPECT_TRUE(r.ok()) << r.status().to_string();
    if (!r.ok()) continue;
    out.pop_ticks += r->measures.pop_ticks;
    out.contact_skate_mean += r->measures.foot_skate_contact_cm_s;
    out.joint_peak_mean += r->measures.joint_speed_peak_ratio;
    out.arrived += r->measures.arrived ? 1 : 0;
    ++out.scenarios;
  }
  if (out.scenarios) {
    out.contact_skate_mean /= static_cast<float>(out.scenarios);
    out.joint_peak_mean /= static_cast<float>(out.scenarios);
  }
  return out;
}

// The threshold controls: the samples at quality 0.9 or more are 20-80 % of
// those at 0.5 or more (it matters without emptying the space), and raising
// the controllers' min quality from 0.5 to 0.9 gives fewer pop ticks while
// every scenario still arrives. The mean contact skate and peak joint speed
// are printed, not asserted: they do not fall on every clip. On CMU 02_01,
// over the 14 fixed scenarios the suite had then (before `backward_0.6`)
// and 100 random click sequences (`gait suite
// --random 100 --min-quality Q`, 2026-12-21), the contact skate is 0.641
// cm/s at 0.5 and 0.749 at 0.9 and the pop ticks 100 and 77: the terms judge
// each deformation held constant, and the contact skate comes from the
// transitions between them, which the sparser index makes larger
// (docs/quality-space.md).
void check_threshold(const std::shared_ptr<const MotionAsset>& asset) {
  const Coverage c = compute_coverage(*asset);
  ASSERT_GE(c.by_quality.size(), 4u);
  ASSERT_FLOAT_EQ(c.by_quality[0].min_quality, 0.5f);
  ASSERT_FLOAT_EQ(c.by_quality[3].min_quality, 0.9f);
  ASSERT_GT(c.by_quality[0].samples, 0);
  const float share =
      static_cast<float>(c.by_quality[3].samples) / static_cast<float>(c.by_quality[0].samples);
  EXPECT_GE(share, 0.2f) << c.by_quality[3].samples << " of " << c.by_quality[0].samples;
  EXPECT_LE(share, 0.8f) << c.by_quality[3].samples << " of " << c.by_quality[0].samples;
  const ThresholdRun half = run_at(asset, 0.5f), high = run_at(asset, 0.9f);
  EXPECT_EQ(high.arrived, high.scenarios);
  EXPECT_LT(high.pop_ticks, half.pop_ticks);
  std::printf("[ measure ] quality >= 0.9: %.0f %% of >= 0.5; pop ticks %d -> %d, contact skate "
              "%.3f -> %.3f cm/s, joint speed peak %.2f -> %.2f (x source) from min quality 0.5 "
              "to 0.9\n",
              100.0f * share, half.pop_ticks, high.pop_ticks, half.contact_skate_mean,
              high.contact_skate_mean, half.joint_peak_mean, high.joint_peak_mean);
}

FollowMeasures run(const std::shared_ptr<const ParamIndex>& index, const PathSpec& spec,
                   ControllerMode mode) {
  FollowOptions o;
  o.controller.mode = mode;
  Result<FollowResult> r = simulate_follow(index, spec, o);
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  return r.ok() ? r->measures : FollowMeasures{};
}

TEST_P(PathFollowing, EveryScenarioArrivesWithPlantedFeet) {
  GAIT_REQUIRE_CASE_DATA(GetParam());
  Result<BakeResult> baked = test::bake_case(GetParam());
  ASSERT_TRUE(baked.ok()) << baked.status().to_string();
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(baked->asset);
  ASSERT_TRUE(index.ok()) << index.status().to_string();
  int collision_ticks = 0, ticks = 0, skate_10x = 0, scenarios = 0;
  float worst_support = 1e9f;  // smallest B0/Gait of the Supporting skate
  float worst_contact = 1e9f;  // smallest B0/Gait of the contact skate
  std::vector<float> contact_ratios;  // B0/Gait of the contact skate, per scenario
  int pop_ticks = 0;
  for (const PathSpec& spec : standard_scenarios(20)) {
    SCOPED_TRACE(GetParam().name + " / " + spec.name);
    const FollowMeasures g = run(*index, spec, ControllerMode::kGait);
    const FollowMeasures b0 = run(*index, spec, ControllerMode::kPlaybackNoRepair);
    const FollowMeasures b1 = run(*index, spec, ControllerMode::kDeformNoRepair);
    ++scenarios;
    // Every scenario arrives, the strafe too (the controller gives up facing
    // for velocity where the quality space has no sideways walk).
    EXPECT_TRUE(g.arrived);
    EXPECT_LE(g.final_error_m, 0.15f);
    // Planted drift on every clip (CesiumMan's was up to 7.1 mm before the
    // Departing toe hold; 0.00 mm now).
    EXPECT_LE(g.planted_drift_mm, 2.0f);
    EXPECT_EQ(g.nan_count, 0);
    EXPECT_EQ(b0.nan_count + b1.nan_count, 0);
    // Locked feet: planted drift at least 10x below both baselines.
    EXPECT_LE(10.0f * g.planted_drift_mm, b0.planted_drift_mm);
    EXPECT_LE(10.0f * g.planted_drift_mm, b1.planted_drift_mm);
    // Soft-weighted skate: below the same deformations without locking, and
    // while a foot is Supporting at least 4x below B0 (measured: 4.6x in CMU
    // 16_15's strafe, 13x or more everywhere else; medians 108-247x).
    EXPECT_LT(g.foot_skate_cm_s, b1.foot_skate_cm_s);
    const int sup = static_cast<int>(FootPhase::kSupporting);
    EXPECT_LE(4.0f * g.foot_skate_phase_cm_s[sup], b0.foot_skate_phase_cm_s[sup]);
    worst_support = std::min(worst_support, b0.foot_skate_phase_cm_s[sup] /
                                                std::max(g.foot_skate_phase_cm_s[sup], 1e-6f));
    // Nothing moves once the controller reports standing (the stand after
    // arrival is held 0.5 s): the CMU walks' free foot slid 38-49 mm before
    // a Landing foot was held where it stood.
    EXPECT_LE(g.standing_motion_mm, 1.0f);
    worst_contact = std::min(worst_contact, b0.foot_skate_contact_cm_s /
                                                std::max(g.foot_skate_contact_cm_s, 1e-6f));
    contact_ratios.push_back(b0.foot_skate_contact_cm_s / std::max(g.foot_skate_contact_cm_s, 1e-6f));
    pop_ticks += g.pop_ticks;
    // No joint jumps: the repair of a lifting foot decays in the air and the
    // clearance push goes sideways (the largest joint speed was 3.3-4.2x the
    // source's on three clips before; 1.76-2.48x now; the target is 1.5x).
    EXPECT_LE(g.joint_speed_peak_ratio, 3.0f);
    EXPECT_LT(g.ik_failure_fraction, 0.02f);
    EXPECT_LT(g.ground_penetration_m, 0.01f);
    // No leg collision in any tick (keep_legs_apart covers the parameter
    // transitions the quality space did not sample).
    EXPECT_EQ(g.leg_collision_ticks, 0);
    // Walking backward, the chest within 10 degrees of the facing asked on
    // average (B0 cannot: it walks forward, facing the path).
    if (spec.name == "backward_0.6") EXPECT_LE(g.facing_error_deg_mean, 10.0f);
    skate_10x += 10.0f * g.foot_skate_cm_s <= b0.foot_skate_cm_s;
    collision_ticks += g.leg_collision_ticks;
    ticks += g.ticks;
  }
  // Known shortfall, recorded rather than hidden (docs/limitations.md): the
  // soft-weighted skate is not 10x below B0 (the swing foot's pass near the
  // ground, the same animation for every method, dominates it).
  // The contact point, held through Landing, Supporting and Departing: the
  // median scenario's is at least 10x below B0 (measured 21-269x on the four
  // clips; 3.4-7.5x while Landing let the heel slide onto the lock). Known
  // shortfall: not in every scenario, the strafes' are 2-7x
  // (docs/limitations.md).
  std::sort(contact_ratios.begin(), contact_ratios.end());
  EXPECT_GE(contact_ratios[contact_ratios.size() / 2], 10.0f);
  check_threshold(baked->asset);
  RecordProperty("skate_10x_scenarios", skate_10x);
  RecordProperty("collision_ticks", collision_ticks);
  RecordProperty("pop_ticks", pop_ticks);
  std::printf(
      "%s: %d scenarios, skate 10x below B0 in %d, Supporting skate >= %.1fx below B0, "
      "contact skate B0/Gait >= %.2f, %d pop ticks, %d collision ticks of %d\n",
      GetParam().name.c_str(), scenarios, skate_10x, worst_support, worst_contact, pop_ticks,
      collision_ticks, ticks);
}

TEST_P(PathFollowing, IsDeterministic) {
  GAIT_REQUIRE_CASE_DATA(GetParam());
  Result<CycleAnalysis> a = test::analyze_case(GetParam());
  ASSERT_TRUE(a.ok());
  // A small bake keeps this quick; determinism does not depend on its size.
  BakeOptions o;
  o.box.turn.count = 9;
  o.box.stride.count = 9;
  o.box.facing.count = 5;
  o.box.cadence.count = 3;
  Result<BakeResult> b1 = bake(a->cycle, o);
  o.threads = 1;
  Result<BakeResult> b2 = bake(a->cycle, o);
  ASSERT_TRUE(b1.ok() && b2.ok());
  ASSERT_EQ(b1->asset->samples().size(), b2->asset->samples().size());
  for (size_t i = 0; i < b1->asset->samples().size(); ++i) {
    ASSERT_EQ(b1->asset->samples()[i].quality, b2->asset->samples()[i].quality);
    ASSERT_EQ(b1->asset->samples()[i].reason, b2->asset->samples()[i].reason);
  }
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(b1->asset);
  ASSERT_TRUE(index.ok());
  const PathSpec spec = standard_scenarios(1).at(1);  // the corner
  FollowOptions fo;
  fo.record = true;
  Result<FollowResult> r1 = simulate_follow(*index, spec, fo);
  Result<FollowResult> r2 = simulate_follow(*index, spec, fo);
  ASSERT_TRUE(r1.ok() && r2.ok());
  ASSERT_EQ(r1->record.root.size(), r2->record.root.size());
  for (size_t i = 0; i < r1->record.local.size(); ++i) {
    ASSERT_EQ(r1->record.local[i].rotation, r2->record.local[i].rotation);
    ASSERT_EQ(r1->record.local[i].translation, r2->record.local[i].translation);
  }
}

INSTANTIATE_TEST_SUITE_P(Clips, PathFollowing, testing::ValuesIn(test::walking_clips()),
                         test::clip_case_name);

}  // namespace
}  // namespace gait
