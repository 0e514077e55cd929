// Coming to a stand: nothing moves once the controller reports standing,
// on every clip, the stands in double support with a foot still Landing
// included (the CMU walks stand so); that foot plants where it stood, and a
// saved state taken while standing restores to the same restart.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "clip_cases.h"
#include "gait/core/math.h"
#include "gait/runtime/controller.h"
#include "gait/runtime/param_index.h"
#include "walker_fixture.h"

namespace gait {
namespace {

using test::ClipCase;

class Stand : public testing::TestWithParam<ClipCase> {};

std::vector<Vec3> world_joints(const Controller& c) {
  std::vector<Vec3> w;
  const Transform root = c.root_transform();
  for (const Transform& m : c.model_pose()) w.push_back(transform_point(root, m.translation));
  return w;
}

float largest_motion(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  float m = 0.0f;
  for (size_t j = 0; j < a.size(); ++j) m = std::max(m, glm::length(a[j] - b[j]));
  return m;
}

TEST_P(Stand, NothingMovesOnceStandingAndALandingFootPlantsWhereItStood) {
  GAIT_REQUIRE_CASE_DATA(GetParam());
  Result<CycleAnalysis> a = test::analyze_case(GetParam());
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  const std::shared_ptr<const MotionAsset> asset = test::small_bake(a->cycle);
  ASSERT_NE(asset, nullptr);
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(asset);
  ASSERT_TRUE(index.ok()) << index.status().to_string();
  const float dt = 1.0f / 60.0f;
  // Stops from several points of the cycle: walking 2.0 .. 3.0 s.
  int held_stands = 0;
  float restart_peak = 0.0f;  // m/s, the fastest joint in the restarts
  for (int k = 0; k < 8; ++k) {
    SCOPED_TRACE("walk of " + std::to_string(120 + 8 * k) + " ticks");
    auto c = std::move(Controller::create(*index).value());
    for (int t = 0; t < 120 + 8 * k; ++t) ASSERT_TRUE(c->tick(dt, Vec2(0.0f, 1.0f), 0.0f).ok());
    int guard = 0;
    while (c->state() != LocomotionState::kStanding && ++guard < 600)
      ASSERT_TRUE(c->tick(dt, Vec2(0.0f), 0.0f).ok());
    ASSERT_EQ(c->state(), LocomotionState::kStanding);
    const std::vector<Vec3> stood = world_joints(*c);
    int landing = -1;
    for (int s = 0; s < kSideCount; ++s)
      if (c->foot(static_cast<Side>(s)).phase == FootPhase::kLanding) landing = s;
    // A second of standing, then a state saved mid-stand.
    for (int t = 0; t < 60; ++t) {
      ASSERT_TRUE(c->tick(dt, Vec2(0.0f), 0.0f).ok());
      ASSERT_LE(largest_motion(stood, world_joints(*c)), 1e-4f) << "tick " << t << " of standing";
    }
    size_t size = 0;
    ASSERT_TRUE(c->save_state({}, &size).ok());
    std::vector<uint8_t> blob(size);
    ASSERT_TRUE(c->save_state(blob, &size).ok());
    auto restored = std::move(Controller::create(*index).value());
    ASSERT_TRUE(restored->load_state(blob).ok());
    // Walking again: the foot that was Landing plants where it stood (its
    // Landing goal), without a jump.
    Vec3 held(0.0f);
    if (landing >= 0) {
      ++held_stands;
      // The Landing foot's lock is not reported as locked (it is not yet
      // on its lock), but where it will plant is fixed: read it at the plant.
      held = c->foot(static_cast<Side>(landing)).lock_position;
    }
    bool planted = landing < 0;
    std::vector<Vec3> prev = world_joints(*c);
    for (int t = 0; t < 90; ++t) {
      ASSERT_TRUE(c->tick(dt, Vec2(0.0f, 1.0f), 0.0f).ok());
      ASSERT_TRUE(restored->tick(dt, Vec2(0.0f, 1.0f), 0.0f).ok());
      ASSERT_EQ(std::memcmp(c->model_pose().data(), restored->model_pose().data(),
                            c->model_pose().size_bytes()), 0) << "tick " << t << " after restart";
      const std::vector<Vec3> now = world_joints(*c);
      // Recorded, not asserted: CesiumMan's restart still pops (its
      // Departing toe is released within a tick at its cadence; see
      // docs/limitations.md).
      restart_peak = std::max(restart_peak, largest_motion(prev, now) / dt);
      prev = now;
      if (!planted && c->foot(static_cast<Side>(landing)).locked) {
        planted = true;
        EXPECT_LE(glm::length(c->foot(static_cast<Side>(landing)).lock_position - held), 0.005f);
      }
    }
    EXPECT_TRUE(planted);
  }
  RecordProperty("stands_with_a_landing_foot", held_stands);
  std::printf("%s: %d of 8 stands with a foot Landing; fastest joint when walking again %.1f m/s\n",
              GetParam().name.c_str(), held_stands, restart_peak);
}

INSTANTIATE_TEST_SUITE_P(Clips, Stand, testing::ValuesIn(test::walking_clips()),
                         test::clip_case_name);

}  // namespace
}  // namespace gait
