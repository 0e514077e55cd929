// Walks that used to never end or to slow down with the path's size: a speed
// below the stand speed (the time limit was 3 x length / speed, and the
// float clock stops advancing at 2^19 s), a path of a million waypoints
// (progress and the path error scanned every segment each tick), and time
// that was summed as a float (2.9 % short over 100 km). Each test here has a
// 120 s ctest timeout: a hang is the failure.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "gait/offline/path_eval.h"
#include "gait/runtime/param_index.h"
#include "walker_fixture.h"

namespace gait {
namespace {

std::shared_ptr<const ParamIndex> walker_index() {
  static const std::shared_ptr<const ParamIndex> index = [] {
    return *ParamIndex::build(test::coarse_walker_asset());
  }();
  return index;
}

PathSpec straight(float length, float speed) {
  PathSpec p;
  p.name = "straight";
  p.waypoints = {Vec2(0.0f, length)};
  p.speed = speed;
  return p;
}

TEST(FollowBounds, ASpeedBelowTheStandSpeedIsRefused) {
  for (float speed : {1e-30f, 0.0f, 0.049f}) {
    Result<FollowResult> r = simulate_follow(walker_index(), straight(10.0f, speed));
    ASSERT_FALSE(r.ok()) << speed;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find("below the controller's stand speed"), std::string::npos)
        << r.status().message();
  }
  EXPECT_TRUE(simulate_follow(walker_index(), straight(1.0f, 0.05f)).ok());
}

TEST(FollowBounds, AMillionWaypointsAreWalkedLikeTwo) {
  PathSpec dense = straight(0.0f, 1.2f);
  dense.waypoints.clear();
  for (int i = 1; i <= 1000000; ++i) dense.waypoints.emplace_back(0.0f, 200.0f * i / 1000000.0f);
  Result<FollowResult> a = simulate_follow(walker_index(), straight(200.0f, 1.2f));
  Result<FollowResult> b = simulate_follow(walker_index(), dense);
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  ASSERT_TRUE(b.ok()) << b.status().to_string();
  EXPECT_TRUE(a->measures.arrived);
  EXPECT_TRUE(b->measures.arrived);
  EXPECT_NEAR(b->measures.time_s, a->measures.time_s, 0.5f);
  EXPECT_NEAR(b->measures.path_error_max_m, a->measures.path_error_max_m, 0.01f);
}

TEST(FollowBounds, TimeIsCountedInTicks) {
  FollowOptions o;
  const PathSpec p = straight(2000.0f, 1.2f);
  Result<FollowResult> r = simulate_follow(walker_index(), p, o);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const FollowMeasures& m = r->measures;
  EXPECT_TRUE(m.arrived);
  EXPECT_EQ(m.time_s, static_cast<float>(m.ticks * static_cast<double>(o.dt)));
  // A time limit stops the walk at exactly that many ticks.
  o.max_time = 100.0f;
  r = simulate_follow(walker_index(), p, o);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->measures.arrived);
  EXPECT_EQ(r->measures.ticks, 6000);
  EXPECT_FLOAT_EQ(r->measures.time_s, 100.0f);
}

TEST(FollowBounds, TheTimeLimitAndTheRecordingAreBounded) {
  EXPECT_FLOAT_EQ(default_follow_time(10.0f, 1.0f), 38.0f);
  EXPECT_FLOAT_EQ(default_follow_time(1e7f, 1.0f), kMaxFollowTime);
  FollowOptions o;
  o.max_time = kMaxFollowTime * 2.0f;
  EXPECT_EQ(simulate_follow(walker_index(), straight(1.0f, 1.0f), o).status().code(),
            StatusCode::kInvalidArgument);
  o.max_time = 0.0f;
  o.record = true;
  o.record_max_time = 10.0f;
  Result<FollowResult> r = simulate_follow(walker_index(), straight(30.0f, 1.2f), o);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_TRUE(r->record.truncated);
  EXPECT_EQ(r->record.root.size(), 600u);
  EXPECT_EQ(r->record.local.size(), 600u * walker_index()->asset().cycle().joint_count());
  EXPECT_GT(r->measures.ticks, 600);
}

}  // namespace
}  // namespace gait
