// The whole-body and contact measures of a walk (gait/offline/motion_meter.h
// and the keys simulate_follow() fills with it): the contact skate, the
// joints' speed peak against the source's own, pop ticks and motion after
// the character reports standing, and the tick rate they are measured at.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "gait/offline/motion_meter.h"
#include "gait/offline/path_eval.h"
#include "gait/runtime/param_index.h"
#include "walker_fixture.h"

namespace gait {
namespace {

const std::shared_ptr<const ParamIndex>& index() {
  static const std::shared_ptr<const ParamIndex> idx = [] {
    Result<std::shared_ptr<const ParamIndex>> r = ParamIndex::build(test::small_walker_asset());
    return r.ok() ? *r : nullptr;
  }();
  return idx;
}

float source_speed() {
  const Cycle& c = index()->asset().cycle();
  return c.cycle_length() / c.duration();
}

FollowMeasures follow(const PathSpec& spec, ControllerMode mode, float dt = 1.0f / 60.0f) {
  FollowOptions o;
  o.dt = dt;
  o.controller.mode = mode;
  Result<FollowResult> r = simulate_follow(index(), spec, o);
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  return r.ok() ? r->measures : FollowMeasures{};
}

PathSpec straight() {
  PathSpec s;
  s.name = "straight";
  s.waypoints = {Vec2(0.0f, 8.0f)};
  s.speed = source_speed();
  return s;
}

TEST(MotionMeter, TheSourceWalkingAsItselfIsItsOwnPeak) {
  ASSERT_NE(index(), nullptr);
  // B0 plays the cycle as recorded: walking straight at the source's speed
  // its fastest joint is the source's own (the start from rest and the
  // stop add a little), and nothing pops.
  const FollowMeasures b0 = follow(straight(), ControllerMode::kPlaybackNoRepair);
  EXPECT_TRUE(b0.arrived);
  EXPECT_GT(b0.source_joint_speed_peak_mps, 2.0f);  // a swinging foot, m/s
  EXPECT_LT(b0.source_joint_speed_peak_mps, 15.0f);
  EXPECT_GE(b0.joint_speed_peak_ratio, 0.95f);
  EXPECT_LE(b0.joint_speed_peak_ratio, 1.5f);
  EXPECT_EQ(b0.pop_ticks, 0);
}

TEST(MotionMeter, ContactSkateIsLowWhereFeetAreLockedAndCountsTheContactsOnly) {
  ASSERT_NE(index(), nullptr);
  const FollowMeasures g = follow(straight(), ControllerMode::kGait);
  const FollowMeasures b0 = follow(straight(), ControllerMode::kPlaybackNoRepair);
  ASSERT_TRUE(g.arrived);
  // B0's contact points slide (the animation's own foot motion, unlocked).
  EXPECT_GT(b0.foot_skate_contact_cm_s, 1.0f);
  EXPECT_LT(g.foot_skate_contact_cm_s, b0.foot_skate_contact_cm_s);
  // The contact measure counts the points in contact, which the stance
  // phases' soft-weighted skate includes: it cannot exceed the whole skate.
  EXPECT_LE(g.foot_skate_contact_cm_s, g.foot_skate_cm_s + 1e-3f);
  EXPECT_LE(b0.foot_skate_contact_cm_s, b0.foot_skate_cm_s + 1e-3f);
  // After arrival the stand is held half a second: nothing moves.
  EXPECT_LE(g.standing_motion_mm, 1.0f);
}

TEST(MotionMeter, SeesAJumpAsAPopAndMotionAfterStanding) {
  ASSERT_NE(index(), nullptr);
  auto c = std::move(Controller::create(index()).value());
  const float dt = 1.0f / 60.0f;
  MotionMeter meter(index()->asset(), dt);
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(c->tick(dt, Vec2(0.0f), 0.0f).ok());
    meter.add_tick(*c);
  }
  ASSERT_EQ(c->state(), LocomotionState::kStanding);
  FollowMeasures still;
  meter.finish(&still);
  EXPECT_EQ(still.pop_ticks, 0);
  EXPECT_LE(still.standing_motion_mm, 1e-3f);
  // Moved by 0.5 m in one tick while standing: 30 m/s for every joint.
  ASSERT_TRUE(c->teleport(Vec2(0.5f, 0.0f), 0.0f).ok());
  ASSERT_TRUE(c->tick(dt, Vec2(0.0f), 0.0f).ok());
  meter.add_tick(*c);
  FollowMeasures jumped;
  meter.finish(&jumped);
  EXPECT_EQ(jumped.pop_ticks, 1);
  EXPECT_NEAR(jumped.joint_speed_peak_ratio * jumped.source_joint_speed_peak_mps, 0.5f / dt, 1.0f);
  EXPECT_NEAR(jumped.standing_motion_mm, 500.0f, 1.0f);
}

TEST(MotionMeter, TheTickRateChangesTheTicksNotTheWalk) {
  ASSERT_NE(index(), nullptr);
  const FollowMeasures at60 = follow(straight(), ControllerMode::kGait, 1.0f / 60.0f);
  for (float hz : {30.0f, 144.0f}) {
    SCOPED_TRACE(hz);
    const FollowMeasures m = follow(straight(), ControllerMode::kGait, 1.0f / hz);
    EXPECT_TRUE(m.arrived);
    EXPECT_NEAR(m.time_s, at60.time_s, 0.25f);
    EXPECT_NEAR(static_cast<float>(m.ticks), at60.ticks * hz / 60.0f, 0.02f * at60.ticks * hz / 60.0f + 2.0f);
    // The source's peak is sampled at the same rate: its ratio stays put.
    EXPECT_NEAR(m.joint_speed_peak_ratio, at60.joint_speed_peak_ratio, 0.15f);
  }
}

}  // namespace
}  // namespace gait
