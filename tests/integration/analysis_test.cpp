// Cycle analysis on every real clip and the built-in walker.
#include <gtest/gtest.h>

#include "clip_cases.h"
#include "gait/offline/gltf_exporter.h"

#include <fstream>

namespace gait {
namespace {

using test::ClipCase;

// The seam error bound: the largest joint mismatch (m) between the cycle's
// last and first frame before the residual is spread.
constexpr float kSeamBound = 0.05f;

class Analysis : public testing::TestWithParam<ClipCase> {};

TEST_P(Analysis, CycleIsAHumanWalk) {
  GAIT_REQUIRE_CASE_DATA(GetParam());
  Result<CycleAnalysis> a = test::analyze_case(GetParam());
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  const CycleReport& r = a->report;
  SCOPED_TRACE(format_cycle_report(*a));
  EXPECT_EQ(a->cycle.phase(Side::kRight, 0), FootPhase::kFlying);
  EXPECT_EQ(a->cycle.phase(Side::kRight, r.frames - 1), FootPhase::kFlying);
  EXPECT_LT(r.seam_error, kSeamBound);
  EXPECT_GE(r.speed_mps, 0.5f);
  EXPECT_LE(r.speed_mps, 2.0f);
  // Every phase appears for each foot.
  for (int s = 0; s < kSideCount; ++s) {
    int seen[kFootPhaseCount] = {};
    for (FootPhase p : a->cycle.phases[s]) ++seen[static_cast<int>(p)];
    for (int p = 0; p < kFootPhaseCount; ++p) EXPECT_GT(seen[p], 0) << "phase " << p << " side " << s;
  }
  if (GetParam().name == "cesium_man") {
    // CesiumMan's animation lifts each foot while it still slides back: it
    // has no double support and short stances. Gait measures that as it is
    // (see docs/quality-space.md); the human ranges below do not hold for it.
    EXPECT_EQ(r.double_support_fraction, 0.0f);
    EXPECT_LT(r.feet[0].stance_fraction, 0.4f);
    EXPECT_TRUE(r.root_motion_derived);
    return;
  }
  for (int s = 0; s < kSideCount; ++s) {
    EXPECT_GE(r.feet[s].stance_fraction, 0.5f) << side_name(static_cast<Side>(s));
    EXPECT_LE(r.feet[s].stance_fraction, 0.75f) << side_name(static_cast<Side>(s));
  }
  EXPECT_GT(r.double_support_fraction, 0.0f);
  EXPECT_GE(r.duration_s, 0.8f);
  EXPECT_LE(r.duration_s, 1.6f);
}

TEST_P(Analysis, LoopIsClosedExactly) {
  GAIT_REQUIRE_CASE_DATA(GetParam());
  Result<CycleAnalysis> a = test::analyze_case(GetParam());
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  const Cycle& c = a->cycle;
  // Consecutive frames differ by a small step, and so do the last and the
  // first (the loop): the seam is no larger than the largest regular step.
  float largest = 0.0f;
  for (int f = 0; f + 1 < c.frame_count; ++f) {
    float d = 0.0f;
    for (int j = 0; j < c.joint_count(); ++j)
      d = std::max(d, 1.0f - std::abs(glm::dot(c.frame(f)[j].rotation, c.frame(f + 1)[j].rotation)));
    largest = std::max(largest, d);
  }
  float seam = 0.0f;
  for (int j = 0; j < c.joint_count(); ++j)
    seam = std::max(seam, 1.0f - std::abs(glm::dot(c.frame(c.frame_count - 1)[j].rotation,
                                                    c.frame(0)[j].rotation)));
  EXPECT_LE(seam, largest * 1.5f + 1e-6f);
  EXPECT_NEAR(c.root[0].x, 0.0f, 1e-5f);
  EXPECT_NEAR(c.root[0].z, 0.0f, 1e-5f);
  // Walks along +Z.
  EXPECT_GT(c.root.back().z, 0.3f);
  EXPECT_NEAR(c.root.back().x, 0.0f, 1e-3f);
}

// The root never walks backward: every frame's step along +Z is >= 0 (to
// 1 mm). On CesiumMan, whose root motion is derived from its feet, it went
// 14 cm back per step while both feet were in the air, the lowest point
// being a foot that swings forward; the stop fitting then missed the target.
TEST_P(Analysis, RootNeverWalksBackward) {
  GAIT_REQUIRE_CASE_DATA(GetParam());
  Result<CycleAnalysis> a = test::analyze_case(GetParam());
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  const Cycle& c = a->cycle;
  float worst = 0.0f;
  int at = -1;
  for (int f = 0; f < c.frame_count; ++f) {
    const float step = c.root[f + 1].z - c.root[f].z;
    if (step < worst) {
      worst = step;
      at = f;
    }
  }
  EXPECT_GE(worst, -0.001f) << "frame " << at;
}

INSTANTIATE_TEST_SUITE_P(Clips, Analysis, testing::ValuesIn(test::walking_clips()),
                         test::clip_case_name);

TEST(AnalysisRealData, RobotExpressiveIkRigIsRejectedWithAReason) {
  GAIT_REQUIRE_DATA(dir);
  Result<Character> ch = import_character((dir / "gltf/RobotExpressive.glb").string());
  ASSERT_TRUE(ch.ok()) << ch.status().to_string();
  Result<LegMap> legs = detect_leg_map(ch->skeleton);
  ASSERT_FALSE(legs.ok());
  EXPECT_EQ(legs.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(legs.status().message().find("not a child of the lower leg"), std::string::npos);
  EXPECT_NE(legs.status().message().find("IK rig"), std::string::npos);
}

TEST(AnalysisRoundTrip, BuiltinWalkerSurvivesGlbExport) {
  Character original = builtin_character();
  const auto path = test::temp_dir("analysis") / "builtin.glb";
  ASSERT_TRUE(export_glb(original, path.string()).ok());
  Result<Character> back = import_character(path.string());
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  Result<CycleAnalysis> a = test::analyze_case({"builtin", ""});
  Result<LegMap> legs = detect_leg_map(back->skeleton);
  ASSERT_TRUE(legs.ok()) << legs.status().to_string();
  Result<CycleAnalysis> b = analyze_cycle(*back, *legs);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->report.frames, b->report.frames);
  EXPECT_NEAR(a->report.duration_s, b->report.duration_s, 0.02f);
  EXPECT_NEAR(a->report.stride_length_m, b->report.stride_length_m, 0.01f);
  EXPECT_NEAR(a->report.speed_mps, b->report.speed_mps, 0.01f);
  for (int s = 0; s < kSideCount; ++s)
    EXPECT_NEAR(a->report.feet[s].stance_fraction, b->report.feet[s].stance_fraction, 0.03f);
  EXPECT_NEAR(a->report.double_support_fraction, b->report.double_support_fraction, 0.03f);
}

TEST(AnalysisErrors, MissingFileAndUnknownType) {
  EXPECT_EQ(import_character("/nonexistent/walk.bvh").status().code(), StatusCode::kNotFound);
  const auto p = test::temp_dir("analysis") / "walk.txt";
  { std::ofstream(p) << "hello"; }
  const Status st = import_character(p.string()).status();
  EXPECT_EQ(st.code(), StatusCode::kUnsupported);
  EXPECT_NE(st.message().find(".bvh"), std::string::npos);
}

TEST(AnalysisErrors, StandingClipIsNotAWalk) {
  Character ch = builtin_character();
  // Freeze the clip on frame 0: feet never leave the ground.
  for (int f = 1; f < ch.clip.frame_count; ++f)
    std::copy(ch.clip.frame(0).begin(), ch.clip.frame(0).end(), ch.clip.frame(f).begin());
  Result<LegMap> legs = detect_leg_map(ch.skeleton);
  ASSERT_TRUE(legs.ok());
  const Status st = analyze_cycle(ch, *legs).status();
  EXPECT_EQ(st.code(), StatusCode::kUnsupported);
  EXPECT_NE(st.message().find("walk"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace gait
