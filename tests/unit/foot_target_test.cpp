// foot_target(): the per-phase goal of the ankle (leg_solver.h), on
// synthetic toe-offs. Metres, Y up, +Z forward; time is in units of the
// Departing phase (progress = t for t in [0, 1), Supporting before, Flying
// after), so velocities are in metres per Departing.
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

// A foot planted flat at `lock` that the (deformed) animation carries away
// while it raises the heel and, from `lift_at` on, lifts the toe.
struct ToeOff {
  Vec3 tip_local{0.0f, -0.05f, 0.15f};  // toe 15 cm ahead of, 5 cm below the ankle
  FootLock lock{{0.1f, 0.08f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}};
  float gap0 = 0.03f;       // FK toe ahead of the locked toe when Departing starts (m)
  float gap_rate = 0.05f;   // ... and drifting further (m per Departing): stride < 1
  float pitch0 = 0.05f;     // heel already rising when Departing starts (rad)
  float pitch_rate = 0.6f;  // rad per Departing
  float yaw0 = 0.0f;        // the body's turn since the lock (rad about +Y)
  float yaw_rate = 0.0f;    // rad per Departing
  float lift_at = 0.65f;    // the FK toe leaves the ground here ...
  float lift_rate = 0.12f;  // ... rising as lift_rate * (t - lift_at)^2 (m)

  Vec3 locked_toe() const { return lock.position + lock.rotation * tip_local; }
  // The foot's root-space rotation in the source (root = world here, but
  // the yaw of the body is applied on top of it in the world).
  Quat source_rotation(float t) const {
    return glm::angleAxis(pitch0 + pitch_rate * t, Vec3(1.0f, 0.0f, 0.0f));
  }
  Quat yaw(float t) const { return glm::angleAxis(yaw0 + yaw_rate * t, Vec3(0.0f, 1.0f, 0.0f)); }
  Vec3 fk_toe(float t) const {
    const float up = t > lift_at ? lift_rate * (t - lift_at) * (t - lift_at) : 0.0f;
    return locked_toe() + Vec3(0.0f, up, gap0 + gap_rate * t);
  }
  FootTarget fk(float t) const {
    const Quat r = glm::normalize(yaw(t) * source_rotation(t));
    return {fk_toe(t) - r * tip_local, r};
  }
  PhaseState phase(float t) const {
    PhaseState ph;
    if (t < 0.0f) {
      ph.phase = FootPhase::kSupporting;
      ph.progress = std::clamp(1.0f + t, 0.0f, 1.0f);
    } else if (t < 1.0f) {
      ph.phase = FootPhase::kDeparting;
      ph.progress = t;
    } else {
      ph.phase = FootPhase::kFlying;
      ph.progress = t - 1.0f;
    }
    return ph;
  }
  bool hold_to_lift = false;  // the controller's rule; false: the bake's
  FootTarget goal(float t) const {
    return foot_target(phase(t), fk(t), source_rotation(t), lock, tip_local, hold_to_lift);
  }
  Vec3 goal_toe(float t) const {
    const FootTarget g = goal(t);
    return g.position + g.rotation * tip_local;
  }
};

// The controller's rule (hold_to_lift): the toe stays where it was planted
// to the end of Departing, lifted by the animation but never released
// within the phase; the foot turns into the animation's orientation. The
// bake's rule releases it into FK by the end.
TEST(FootTargetDeparting, HeldToLiftTheToeStaysWhereItWasPlanted) {
  ToeOff held;
  held.hold_to_lift = true;
  ToeOff released;
  float worst_slide = 0.0f;
  for (float t = 0.0f; t < 1.0f; t += 0.01f) {
    SCOPED_TRACE(t);
    worst_slide = std::max(worst_slide, glm::length(horizontal(held.goal_toe(t) - held.locked_toe())));
    // Its height is the animation's (eased in over the first quarter).
    if (t >= 0.25f) EXPECT_NEAR(held.goal_toe(t).y, held.fk_toe(t).y, 1e-5f);
  }
  EXPECT_LT(worst_slide, 1e-5f);
  const float end = 0.999f;
  EXPECT_LT(rotation_angle(held.goal(end).rotation, held.fk(end).rotation), 1e-2f);
  // Released, the goal is the animation's by the end of Departing, some
  // 8 cm from the planted toe here.
  EXPECT_LT(glm::length(released.goal_toe(end) - released.fk_toe(end)), 1e-3f);
  EXPECT_GT(glm::length(horizontal(released.goal_toe(end) - released.locked_toe())), 0.07f);
}

TEST(FootTargetDeparting, HoldsTheToeWhileTheAnimationKeepsItDown) {
  ToeOff f;
  f.yaw0 = 0.2f;  // the body turned since the lock: the foot pivots on its toe
  f.yaw_rate = 0.3f;
  int checked = 0;
  for (float t = 0.0f; t <= f.lift_at; t += 0.01f) {
    SCOPED_TRACE(t);
    // The animation moves the toe away (3 to 6 cm) ...
    ASSERT_GT(glm::length(horizontal(f.fk_toe(t) - f.locked_toe())), 0.029f);
    // ... the goal keeps it where it was planted.
    EXPECT_LT(glm::length(horizontal(f.goal_toe(t) - f.locked_toe())), 1e-5f);
    ++checked;
  }
  EXPECT_GT(checked, 60);
  // Past the ease-in the toe is at the animation's height and the heel rises
  // with the animation: the foot turns about the planted toe.
  for (float t = 0.3f; t <= f.lift_at; t += 0.05f) {
    SCOPED_TRACE(t);
    EXPECT_NEAR(f.goal_toe(t).y, f.fk_toe(t).y, 1e-5f);
    EXPECT_GT(f.goal(t).position.y, f.goal(t - 0.05f).position.y);
  }
}

TEST(FootTargetDeparting, ReleasesTheToeWhenTheAnimationLiftsIt) {
  ToeOff f;
  f.lift_at = 0.2f;  // an early toe-off: 4.8 cm up by t = 0.6
  f.lift_rate = 0.3f;
  const float t = 0.6f;  // before the forced release of the last 30 %
  const float gap = glm::length(horizontal(f.fk_toe(t) - f.locked_toe()));
  ASSERT_GT(gap, 0.05f);
  EXPECT_LT(glm::length(horizontal(f.goal_toe(t) - f.fk_toe(t))), 1e-4f);
  // While the toe was still down, it was held.
  EXPECT_LT(glm::length(horizontal(f.goal_toe(0.2f) - f.locked_toe())), 1e-5f);
}

TEST(FootTargetDeparting, ReachesFkByTheEndEvenWithTheToeDown) {
  ToeOff f;
  f.lift_at = 2.0f;   // the animation never lifts the toe within Departing
  f.gap0 = 0.15f;     // a large planted-to-FK gap (a short stride)
  f.yaw0 = 0.5f;      // and a large turn since the lock
  for (float t : {0.999f, 0.9999f, 1.0f - 1e-6f}) {
    SCOPED_TRACE(t);
    const FootTarget g = f.goal(t), fk = f.fk(t);
    EXPECT_EQ(f.phase(t).phase, FootPhase::kDeparting);
    EXPECT_LT(glm::length(g.position - fk.position), 2e-4f);
    EXPECT_LT(rotation_angle(g.rotation, fk.rotation), 2e-3f);
  }
  // Halfway the toe is still planted: the gap is crossed at the end.
  EXPECT_LT(glm::length(horizontal(f.goal_toe(0.5f) - f.locked_toe())), 1e-5f);
}

// Position and one-sided velocities (finite differences, metres per
// Departing) on both sides of a phase boundary at time b.
struct Boundary {
  Vec3 before, after, v_before, v_after;
  Quat r_before, r_after;
};
Boundary across(const ToeOff& f, float b, float h) {
  // The goal just left of b is the limit of the phase before; at b itself
  // the phase after starts.
  const float left = std::nextafter(b, -1.0f);
  Boundary x;
  x.before = f.goal(left).position;
  x.after = f.goal(b).position;
  x.v_before = (x.before - f.goal(b - h).position) / h;
  x.v_after = (f.goal(b + h).position - x.after) / h;
  x.r_before = f.goal(left).rotation;
  x.r_after = f.goal(b).rotation;
  return x;
}

TEST(FootTargetDeparting, LeavesSupportingWithoutAJump) {
  ToeOff f;  // the heel is already 0.05 rad up when Departing starts
  f.yaw0 = 0.3f;
  const Boundary x = across(f, 0.0f, 2e-3f);
  // Supporting holds the lock.
  EXPECT_LT(glm::length(x.before - f.lock.position), 1e-6f);
  EXPECT_LT(glm::length(x.v_before), 1e-4f);
  // Departing starts on it, at rest.
  EXPECT_LT(glm::length(x.after - x.before), 1e-5f);
  EXPECT_LT(rotation_angle(x.r_after, x.r_before), 1e-3f);
  EXPECT_LT(glm::length(x.v_after), 0.02f);
  // (the FK foot itself moves at > 0.05 m per Departing here)
  EXPECT_GT(glm::length((f.fk(2e-3f).position - f.fk(0.0f).position) / 2e-3f), 0.05f);
}

TEST(FootTargetDeparting, JoinsFlyingWithoutAJump) {
  for (float lift_at : {0.5f, 0.8f, 2.0f}) {
    SCOPED_TRACE(lift_at);
    ToeOff f;
    f.lift_at = lift_at;
    f.gap0 = 0.1f;
    f.yaw_rate = 0.4f;
    const float h = 1e-3f;
    const Boundary x = across(f, 1.0f, h);
    EXPECT_LT(glm::length(x.after - x.before), 1e-4f);
    EXPECT_LT(rotation_angle(x.r_after, x.r_before), 2e-3f);
    // Flying's velocity is the FK foot's; Departing arrives with it (the
    // release's slope vanishes at the end, up to O(h) of the finite
    // difference: 6 h / 0.3^2 of the 0.15 m gap).
    const Vec3 v_fk = (f.fk(1.0f).position - f.fk(1.0f - h).position) / h;
    EXPECT_LT(glm::length(x.v_before - v_fk), 0.02f + 0.05f * glm::length(v_fk));
    EXPECT_LT(glm::length(x.v_before - x.v_after), 0.05f + 0.05f * glm::length(v_fk));
  }
}

TEST(FootTargetDeparting, HasNoKinkAnywhere) {
  // Second differences stay O(h^2) through Supporting, Departing and
  // Flying: a velocity jump dv would show as dv * h.
  ToeOff f;
  f.lift_at = 0.5f;
  f.yaw_rate = 0.4f;
  const float h = 1e-3f;
  float worst = 0.0f, where = 0.0f;
  for (float t = -0.2f; t < 1.2f; t += 0.5f * h) {
    const Vec3 d2 = f.goal(t + h).position - 2.0f * f.goal(t).position + f.goal(t - h).position;
    const float a = glm::length(d2) / (h * h);
    if (a > worst) worst = a, where = t;
  }
  // The largest legitimate acceleration: the 8 cm gap crossed in the last
  // 30 % (6 / 0.3^2 * 0.08 = 5.3), the ease-in of the heel rise, the FK's own.
  EXPECT_LT(worst, 60.0f) << "at t = " << where;
}

TEST(FootTargetDeparting, WithoutAToeTheAnkleIsHeld) {
  ToeOff f;
  f.tip_local = Vec3(0.0f);  // no toe joint: the ankle plays the toe's part
  f.lift_at = 0.6f;
  for (float t : {0.1f, 0.3f, 0.55f}) {
    SCOPED_TRACE(t);
    EXPECT_LT(glm::length(horizontal(f.goal(t).position - f.lock.position)), 1e-5f);
  }
  const float end = 1.0f - 1e-6f;
  EXPECT_LT(glm::length(f.goal(end).position - f.fk(end).position), 2e-4f);
}

TEST(FootTargetLanding, HoldsTheHeelOverTheLockWhileItSettles) {
  // Landing spans t in [0, 1) here; the FK foot comes down and forward.
  const FootLock lock{{0.0f, 0.08f, 0.5f}, {1.0f, 0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}};
  auto fk = [](float t) {
    return FootTarget{{0.0f, 0.11f - 0.03f * t, 0.42f + 0.1f * t},
                      glm::angleAxis(-0.2f * (1.0f - t), Vec3(1.0f, 0.0f, 0.0f))};
  };
  auto goal = [&](float t) {
    PhaseState ph;
    ph.phase = t < 1.0f ? FootPhase::kLanding : FootPhase::kSupporting;
    ph.progress = t < 1.0f ? t : t - 1.0f;
    return foot_target(ph, fk(t), fk(t).rotation, lock, Vec3(0.0f, -0.05f, 0.15f));
  };
  const float h = 1e-3f;
  // The heel does not slide: over the lock horizontally all through Landing
  // (the swing brought it there, FootGoalInput::landing_offset).
  for (float t : {0.0f, 0.2f, 0.5f, 0.8f, 0.999f}) {
    SCOPED_TRACE(t);
    EXPECT_LT(glm::length(horizontal(goal(t).position - lock.position)), 1e-6f);
  }
  // Its height comes in as FK's, with FK's vertical speed ...
  EXPECT_NEAR(goal(0.0f).position.y, fk(0.0f).position.y, 1e-6f);
  const float vy_fk = (fk(h).position.y - fk(0.0f).position.y) / h;
  EXPECT_NEAR((goal(h).position.y - goal(0.0f).position.y) / h, vy_fk, 0.01f);
  // ... and goes into Supporting on the lock, at rest, turned as the lock.
  const float left = std::nextafter(1.0f, 0.0f);
  EXPECT_LT(glm::length(goal(left).position - lock.position), 1e-5f);
  EXPECT_LT(glm::length((goal(left).position - goal(1.0f - h).position) / h), 0.01f);
  EXPECT_LT(rotation_angle(goal(left).rotation, lock.rotation), 1e-3f);
  EXPECT_EQ(goal(1.0f).position, lock.position);
}

// The swing's aim at its landing (the share of FootGoalInput::landing_offset
// repair_legs() adds to a Flying foot's FK goal): none while the foot lifts,
// all of it before it comes down, rising without a step between.
TEST(LandingAim, BlendsInOverTheSwingWithoutAStep) {
  EXPECT_EQ(landing_aim(0.0f), 0.0f);
  EXPECT_EQ(landing_aim(0.5f), 0.0f);
  EXPECT_EQ(landing_aim(0.9f), 1.0f);
  EXPECT_EQ(landing_aim(1.0f), 1.0f);
  float last = 0.0f;
  for (float p = 0.0f; p <= 1.0f; p += 0.01f) {
    const float a = landing_aim(p);
    EXPECT_GE(a, last);
    EXPECT_LE(a - last, 0.05f) << p;  // no step
    last = a;
  }
}

}  // namespace
}  // namespace gait
