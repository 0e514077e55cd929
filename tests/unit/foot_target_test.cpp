// foot_target(): the per-phase goal of the ankle (leg_solver.h), on a
// synthetic step: a foot held by its toe while the heel rises, lifted, swung
// and brought down onto the next lock, with an animation (FK) that drifts
// away from the planted foot as a deformed cycle does. Metres, Y up, +Z
// forward; time t is in frames from toe-off (Departing is t in [-10, 0),
// Flying [0, 20), Landing [20, 24), Supporting after).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gait/runtime/leg_solver.h"

namespace gait {
namespace {

Vec3 horizontal(Vec3 v) { return {v.x, 0.0f, v.z}; }
float rotation_angle(const Quat& a, const Quat& b) {
  return 2.0f * std::acos(std::min(1.0f, std::abs(glm::dot(a, b))));
}

constexpr float kDepart = 10.0f, kFly = 20.0f, kLand = 4.0f, kSwingEnd = 14.0f;

struct Step {
  Vec3 tip_local{0.0f, -0.05f, 0.15f};  // toe 15 cm ahead of, 5 cm below the ankle
  // The stance left behind and the one to come.
  FootLock left{{0.1f, 0.08f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}};
  FootLock next{{0.12f, 0.08f, 1.30f}, {1.0f, 0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}};
  float drift = 0.004f;  // m per frame the animation drifts ahead of the held toe
  float yaw_rate = 0.01f;  // rad per frame the body turns

  // The animated foot: over Departing the heel rises about a toe that
  // drifts; in the air it travels to 6 cm short of the next lock (the
  // deformation is off by that), rising and coming down; in Landing it
  // settles forward by 3 cm more.
  FootTarget fk(float t) const {
    const Quat yaw = glm::angleAxis(yaw_rate * (t + kDepart), Vec3(0.0f, 1.0f, 0.0f));
    if (t < 0.0f) {
      const float p = (t + kDepart) / kDepart;
      const Quat r = glm::normalize(yaw * glm::angleAxis(0.6f * p, Vec3(1.0f, 0.0f, 0.0f)));
      const Vec3 toe = left.position + tip_local + Vec3(0.0f, 0.0f, drift * (t + kDepart));
      return {toe - r * tip_local, r};
    }
    const Vec3 start = fk(-1e-4f).position;
    const Vec3 end = next.position - Vec3(0.0f, 0.0f, 0.06f);
    if (t < kFly) {
      const float p = t / kFly;
      const float s = p * p * (3.0f - 2.0f * p);
      Vec3 a = start + (end - start) * s;
      a.y += 0.15f * std::sin(3.14159265f * p);
      // The heel rise of toe-off flattens out in the air.
      return {a, glm::normalize(yaw * glm::angleAxis(0.6f * (1.0f - s), Vec3(1.0f, 0.0f, 0.0f)))};
    }
    const float p = std::min(1.0f, (t - kFly) / kLand);
    return {end + Vec3(0.0f, 0.0f, 0.03f * p), yaw};
  }

  PhaseState phase(float t) const {
    PhaseState ph;
    if (t < 0.0f) {
      ph.phase = FootPhase::kDeparting;
      ph.progress = (t + kDepart) / kDepart;
    } else if (t < kFly) {
      ph.phase = FootPhase::kFlying;
      ph.progress = t / kFly;
      ph.frames_into_swing = t;
      ph.swing_frames = kSwingEnd;
      ph.flying_frames = kFly;
      ph.air = t < kSwingEnd ? AirStage::kSwinging : AirStage::kReaching;
    } else if (t < kFly + kLand) {
      ph.phase = FootPhase::kLanding;
      ph.progress = (t - kFly) / kLand;
    } else {
      ph.phase = FootPhase::kSupporting;
    }
    return ph;
  }

  // The input as the bake and the controller make it.
  FootGoalInput input(float t, bool pinned = true) const {
    FootGoalInput in;
    in.phase = phase(t);
    in.pinned = pinned;
    in.tip_local = tip_local;
    in.fk_source_rotation = glm::conjugate(glm::angleAxis(yaw_rate * (t + kDepart),
                                                          Vec3(0.0f, 1.0f, 0.0f))) *
                            fk(t).rotation;
    in.lock = t < 0.0f ? left : next;
    FkFoot at_land;
    at_land.ankle = fk(kFly).position;
    in.landing_offset = landing_offset(next, at_land);
    FkFoot off;
    off.ankle = fk(0.0f).position;
    off.toe = off.ankle + fk(0.0f).rotation * tip_local;
    off.rotation = fk(0.0f).rotation;
    swing_from_held_toe(left, tip_local, off, &in.swing);
    in.swing.end = kSwingEnd;
    in.swing.to = in.landing_offset;
    return in;
  }
  FootTarget goal(float t, bool pinned = true) const { return foot_target(input(t, pinned), fk(t)); }
  Vec3 goal_toe(float t) const {
    const FootTarget g = goal(t);
    return g.position + g.rotation * tip_local;
  }
};

TEST(FootTargetSupporting, IsTheLock) {
  Step s;
  const FootTarget g = s.goal(kFly + kLand + 1.0f);
  EXPECT_EQ(g.position, s.next.position);
  EXPECT_EQ(g.rotation, s.next.rotation);
}

TEST(FootTargetDeparting, HoldsTheToeToTheEndOfDeparting) {
  Step s;
  for (float t = -kDepart; t < 0.0f; t += 0.25f) {
    SCOPED_TRACE(t);
    const Vec3 held = s.left.position + s.left.rotation * s.tip_local;
    EXPECT_LT(glm::length(horizontal(s.goal_toe(t) - held)), 1e-5f);
  }
  // The animation had drifted 4 cm away: the toe was not released.
  EXPECT_GT(glm::length(horizontal(s.fk(-1e-3f).position - s.goal(-1e-3f).position)), 0.035f);
}

TEST(FootTargetSwing, StartsWhereTheHeldToeIsAtTheAnimationsSpeed) {
  Step s;
  const float e = 1e-3f;
  // Position: the toe at the last instant of Departing and the first of Flying.
  EXPECT_LT(glm::length(s.goal_toe(e) - s.goal_toe(-e)), 2e-3f);
  // Then it leaves as the animation does (the offset starts at rest).
  const Vec3 v_goal = (s.goal(2 * e).position - s.goal(e).position) / e;
  const Vec3 v_fk = (s.fk(2 * e).position - s.fk(e).position) / e;
  EXPECT_LT(glm::length(v_goal - v_fk), 1e-3f);  // m per frame
}

TEST(FootTargetSwing, CarriesTheOffsetToTheLandingAndIsSmooth) {
  Step s;
  // At the window's end and while reaching, the goal is FK plus the
  // landing offset: the ankle arrives above the next lock.
  for (float t : {kSwingEnd, kSwingEnd + 3.0f, kFly - 1e-3f}) {
    SCOPED_TRACE(t);
    const FootGoalInput in = s.input(t);
    EXPECT_LT(glm::length(s.goal(t).position - (s.fk(t).position + in.landing_offset)), 1e-4f);
  }
  EXPECT_LT(glm::length(horizontal(s.goal(kFly - 1e-3f).position - s.next.position)), 2e-4f);
  // Continuous through the whole step (no jump in position).
  float worst = 0.0f;
  for (float t = -kDepart + 0.01f; t < kFly + kLand + 2.0f; t += 0.01f)
    worst = std::max(worst, glm::length(s.goal(t).position - s.goal(t - 0.01f).position));
  EXPECT_LT(worst, 0.01f);  // at most 1 cm per hundredth of a frame
}

TEST(FootTargetLanding, KeepsTheAnkleWhereItPlants) {
  Step s;
  for (float t = kFly; t < kFly + kLand; t += 0.1f) {
    SCOPED_TRACE(t);
    const FootTarget g = s.goal(t);
    EXPECT_LT(glm::length(horizontal(g.position - s.next.position)), 1e-5f);
    EXPECT_NEAR(g.position.y, s.fk(t).position.y, 1e-6f);  // settling as animated
  }
  // The animation is 3 cm off the lock still (6 cm short, settling 3 cm
  // forward meanwhile); the goal does not move.
  EXPECT_GT(glm::length(horizontal(s.fk(kFly + kLand - 0.01f).position - s.next.position)), 0.025f);
}

TEST(FootTargetUnpinned, FollowsTheAnimationOutsideTheSwing) {
  Step s;
  for (float t : {-5.0f, kSwingEnd + 2.0f, kFly + 1.0f, kFly + kLand + 1.0f}) {
    SCOPED_TRACE(t);
    const FootTarget g = s.goal(t, /*pinned=*/false);
    EXPECT_EQ(g.position, s.fk(t).position);
    EXPECT_EQ(g.rotation, s.fk(t).rotation);
  }
}

TEST(SwingOffset, MeetsBothEndsInPositionAndRate) {
  SwingPlan p;
  p.start = 2.0f;
  p.end = 12.0f;
  p.from = Vec3(0.1f, 0.05f, -0.2f);
  p.from_rate = Vec3(0.0f, 0.0f, 0.03f);
  p.to = Vec3(-0.02f, 0.0f, 0.04f);
  p.to_rate = Vec3(0.01f, 0.0f, 0.0f);
  p.from_rotation = glm::angleAxis(0.4f, Vec3(0.0f, 1.0f, 0.0f));
  const float e = 1e-3f;
  EXPECT_LT(glm::length(swing_offset(p, p.start) - p.from), 1e-6f);
  EXPECT_LT(glm::length(swing_offset(p, p.end) - p.to), 1e-6f);
  EXPECT_LT(glm::length((swing_offset(p, p.start + e) - swing_offset(p, p.start)) / e - p.from_rate),
            1e-3f);
  EXPECT_LT(glm::length((swing_offset(p, p.end) - swing_offset(p, p.end - e)) / e - p.to_rate),
            1e-3f);
  // Clamped outside the plan.
  EXPECT_LT(glm::length(swing_offset(p, 0.0f) - p.from), 1e-6f);
  EXPECT_LT(glm::length(swing_offset(p, 20.0f) - p.to), 1e-6f);
  // The rotation goes from from_rotation to none.
  EXPECT_LT(rotation_angle(swing_rotation(p, p.start), p.from_rotation), 1e-3f);
  EXPECT_LT(rotation_angle(swing_rotation(p, p.end), Quat(1.0f, 0.0f, 0.0f, 0.0f)), 1e-3f);
  EXPECT_TRUE(in_swing(p, 11.9f));
  EXPECT_FALSE(in_swing(p, 12.0f));
}

}  // namespace
}  // namespace gait
