// What the analysis refuses and how it says so: a clip that is not a walk
// (with what was measured), and a skeleton whose legs are not found (a
// short line, however many joints it has).
#include <gtest/gtest.h>

#include <string>

#include "gait/offline/builtin_walker.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/offline/walk_check.h"
#include "test_support.h"

namespace gait {
namespace {

Result<CycleAnalysis> analyze(const Character& ch) {
  Result<LegMap> legs = detect_leg_map(ch.skeleton);
  if (!legs.ok()) return legs.status();
  return analyze_cycle(ch, *legs);
}

TEST(WalkCheck, AClipPlayedFarTooSlowIsNotAWalk) {
  // The built-in walker at 0.1 frames per second (as a BVH Frame Time of
  // 10 s would give): a 370 s cycle.
  Character ch = builtin_character();
  ch.clip.fps = 0.1f;
  Result<CycleAnalysis> a = analyze(ch);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), StatusCode::kUnsupported);
  const std::string& m = a.status().message();
  EXPECT_NE(m.find(ch.name + ": not a walk: one cycle"), std::string::npos) << m;
  EXPECT_NE(m.find("check the clip's frame rate: it plays at 0.1 frames per second"),
            std::string::npos)
      << m;
}

TEST(WalkCheck, TheLimitsAndTheirMessages) {
  CycleReport r;
  r.frames = 37;
  r.duration_s = 1.2f;
  r.speed_mps = 1.1f;
  r.leg_length_m = 0.9f;
  EXPECT_TRUE(check_walk(r, "w", 30.0f).ok());
  r.duration_s = kMinWalkCycleSeconds;
  EXPECT_TRUE(check_walk(r, "w", 30.0f).ok());
  r.duration_s = kMaxWalkCycleSeconds;
  EXPECT_TRUE(check_walk(r, "w", 30.0f).ok());
  r.duration_s = 1.2f;
  r.speed_mps = 0.01f;  // the legs moved in the wrong unit
  const Status s = check_walk(r, "w", 30.0f);
  EXPECT_EQ(s.code(), StatusCode::kUnsupported);
  EXPECT_EQ(s.message(),
            "w: not a walk: one cycle (37 frames) lasts 1.2 s and moves at 0.01 m/s; a walk cycle "
            "lasts 0.25..5 s and moves at 0.05..10 m/s; check the clip's units: its legs are 0.9 m "
            "long (for a BVH, give --scale, metres per file unit)");
}

TEST(WalkCheck, TheWalkerAndTheRealClipsAreWalks) {
  EXPECT_TRUE(analyze(builtin_character()).ok());
  GAIT_REQUIRE_DATA(data);
  for (const char* f : {"bvh/cmu_02_01_walk.bvh", "bvh/cmu_16_15_walk.bvh", "gltf/CesiumMan.glb"}) {
    Result<Character> ch = import_character((data / f).string());
    ASSERT_TRUE(ch.ok()) << ch.status().to_string();
    Result<CycleAnalysis> a = analyze(*ch);
    EXPECT_TRUE(a.ok()) << f << ": " << a.status().to_string();
  }
}

TEST(LegMapMessage, AThousandsOfJointsChainGivesOneShortLine) {
  Skeleton s;
  for (int i = 0; i < 5000; ++i) {
    s.names.push_back("J" + std::to_string(i));
    s.parents.push_back(i - 1);
    s.rest.push_back(Transform{});
  }
  Result<LegMap> legs = detect_leg_map(s);
  ASSERT_FALSE(legs.ok());
  const std::string& m = legs.status().message();
  EXPECT_LT(m.size(), 700u) << m.size() << " characters";
  EXPECT_NE(m.find("Joints: J0, J1, J2"), std::string::npos) << m;
  EXPECT_NE(m.find("J39 and 4960 more (5000 joints)"), std::string::npos) << m;
}

}  // namespace
}  // namespace gait
