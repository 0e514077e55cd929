// What FootState says of a foot against what the posed foot does: locked
// only while the foot or its toe is pinned to the world, the contact point
// on the ground, which part holds it, the contact weight, and teleport()
// unlocking a walking character's feet until they plant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "gait/runtime/controller.h"
#include "foot_truth.h"
#include "test_support.h"
#include "walker_fixture.h"

namespace gait {
namespace {

constexpr float kDt = 1.0f / 60.0f;

const std::shared_ptr<const ParamIndex>& walker_index() { return test::small_walker_index(); }

std::unique_ptr<Controller> make(const ControllerSettings& s = {}) {
  Result<std::unique_ptr<Controller>> c = Controller::create(walker_index(), s);
  EXPECT_TRUE(c.ok()) << c.status().to_string();
  return c.ok() ? std::move(c).value() : nullptr;
}

float horizontal(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

TEST(FootState, LockedOnlyWhileTheFootOrItsToeIsPinned) {
  ASSERT_NE(walker_index(), nullptr);
  auto c = make();
  ASSERT_NE(c, nullptr);
  const test::FootTruth t = test::check_foot_truth(*c);
  EXPECT_EQ(t.violation, "");
  EXPECT_LE(t.worst_drift_m, 2.0f * FootState::kPinTolerance)
      << "a part reported pinned moved in the world";
  // The flag is not simply off: nearly every Supporting tick is pinned, and
  // toes are held into Departing.
  EXPECT_GE(t.supporting_locked, 0.95 * t.supporting)
      << t.supporting_locked << " of " << t.supporting;
  EXPECT_GT(t.toe_locked, 20);
  std::printf("[ measure ] pinned: %d of %d Supporting and %d of %d Departing foot-ticks; "
              "a pinned part moved at most %.3f mm\n",
              t.supporting_locked, t.supporting, t.toe_locked, t.departing,
              1000.0f * t.worst_drift_m);
}

TEST(FootState, ContactWeightRisesOverLandingAndFallsOverDeparting) {
  ASSERT_NE(walker_index(), nullptr);
  auto c = make();
  ASSERT_NE(c, nullptr);
  float last[kSideCount] = {0.0f, 0.0f};
  FootPhase last_phase[kSideCount] = {FootPhase::kFlying, FootPhase::kFlying};
  int rising = 0, falling = 0;
  for (int i = 0; i < 60 * 6; ++i) {
    ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
    if (i < 60) continue;
    for (int s = 0; s < kSideCount; ++s) {
      const FootState& f = c->foot(static_cast<Side>(s));
      SCOPED_TRACE(testing::Message() << "tick " << i << ", foot " << s);
      if (f.phase == last_phase[s] && f.phase == FootPhase::kLanding) {
        EXPECT_GE(f.contact, last[s]);
        ++rising;
      }
      if (f.phase == last_phase[s] && f.phase == FootPhase::kDeparting) {
        EXPECT_LE(f.contact, last[s]);
        ++falling;
      }
      // Into Departing from a full contact, out of it to none: no step
      // larger than the weight's own slope over a tick at this speed.
      if (f.phase == FootPhase::kDeparting && last_phase[s] == FootPhase::kSupporting)
        EXPECT_GE(f.contact, 0.5f);
      if (f.phase == FootPhase::kFlying && last_phase[s] == FootPhase::kDeparting)
        EXPECT_LE(last[s], 0.5f);
      last[s] = f.contact;
      last_phase[s] = f.phase;
    }
  }
  EXPECT_GT(rising, 0);
  EXPECT_GT(falling, 0);
}

TEST(FootState, BaselinesAndTheLevelOfDetailWithoutRepairPinNothing) {
  ASSERT_NE(walker_index(), nullptr);
  ControllerSettings b0;
  b0.mode = ControllerMode::kPlaybackNoRepair;
  auto baseline = make(b0);
  auto lod = make();
  ASSERT_NE(baseline, nullptr);
  ASSERT_NE(lod, nullptr);
  ControllerLod l;
  l.skip_leg_repair = true;
  ASSERT_TRUE(lod->set_lod(l).ok());
  int supporting = 0;
  for (int i = 0; i < 60 * 4; ++i) {
    ASSERT_TRUE(baseline->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
    ASSERT_TRUE(lod->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
    for (const Controller* c : {baseline.get(), lod.get()})
      for (int s = 0; s < kSideCount; ++s) {
        const FootState& f = c->foot(static_cast<Side>(s));
        ASSERT_FALSE(f.locked) << "tick " << i;
        ASSERT_EQ(f.contact_part, test::contact_part_of(f.phase));
        if (f.phase == FootPhase::kSupporting) {
          ASSERT_EQ(f.contact, 1.0f);
          ++supporting;
        }
      }
  }
  EXPECT_GT(supporting, 0);
}

TEST(FootState, TeleportWhileWalkingUnlocksTheFeetUntilTheyPlant) {
  ASSERT_NE(walker_index(), nullptr);
  auto c = make();
  ASSERT_NE(c, nullptr);
  for (int i = 0; i < 90; ++i) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
  // Teleport when one foot is Supporting (and so was locked).
  int guard = 0;
  while (c->foot(Side::kLeft).phase != FootPhase::kSupporting &&
         c->foot(Side::kRight).phase != FootPhase::kSupporting && guard++ < 120)
    ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
  ASSERT_EQ(c->state(), LocomotionState::kWalking);
  ASSERT_TRUE(c->foot(Side::kLeft).locked || c->foot(Side::kRight).locked);
  ASSERT_TRUE(c->teleport(Vec2(5.0f, -3.0f), 2.0f).ok());
  bool planted[kSideCount] = {false, false};
  bool passed_landing[kSideCount] = {false, false};
  for (int s = 0; s < kSideCount; ++s) EXPECT_FALSE(c->foot(static_cast<Side>(s)).locked) << s;
  for (int i = 0; i < 120; ++i) {
    ASSERT_TRUE(c->tick(kDt, Vec2(std::sin(2.0f), std::cos(2.0f)) * 1.2f, 2.0f).ok());
    for (int s = 0; s < kSideCount; ++s) {
      const FootState& f = c->foot(static_cast<Side>(s));
      if (f.phase == FootPhase::kFlying || f.phase == FootPhase::kLanding) passed_landing[s] = true;
      // Unlocked until the foot has come down again.
      if (!passed_landing[s]) ASSERT_FALSE(f.locked) << "tick " << i << ", foot " << s;
      if (passed_landing[s] && f.phase == FootPhase::kSupporting && f.locked) planted[s] = true;
    }
  }
  EXPECT_TRUE(planted[0] && planted[1]) << "each foot plants again at its next Supporting";
}

TEST(FootState, TeleportWhileStandingPlantsTheFeetWhereTheyStand) {
  ASSERT_NE(walker_index(), nullptr);
  auto c = make();
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->state(), LocomotionState::kStanding);
  ASSERT_TRUE(c->teleport(Vec2(-2.0f, 4.0f), -1.0f).ok());
  int locked = 0;
  for (int s = 0; s < kSideCount; ++s) {
    const FootState& f = c->foot(static_cast<Side>(s));
    if (f.phase == FootPhase::kSupporting) {
      EXPECT_TRUE(f.locked) << s;
      EXPECT_LE(horizontal(f.ankle_position, f.lock_position), FootState::kPinTolerance);
    }
    locked += f.locked ? 1 : 0;
  }
  EXPECT_GE(locked, 1);
}

}  // namespace
}  // namespace gait
