// keep_legs_apart(): the run-time clearance between the legs (leg_solver.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "gait/runtime/leg_solver.h"

namespace gait {
namespace {

// Two legs in root space (metres, Y up, +Z forward): the left one planted
// straight under its hip, the right one swinging across in front of it.
struct CrossedLegs {
  LegPose fk[kSideCount];
  FootGoalInput in[kSideCount];
  float radii[kSideCount][3] = {{0.07f, 0.05f, 0.04f}, {0.07f, 0.05f, 0.04f}};

  explicit CrossedLegs(FootPhase right_phase) {
    auto leg = [](Vec3 hip, Vec3 knee, Vec3 ankle) {
      LegPose p;
      p.upper.translation = hip;
      p.lower.translation = knee;
      p.foot.translation = ankle;
      p.tip = ankle + Vec3(0.0f, -0.05f, 0.15f);
      return p;
    };
    const int l = static_cast<int>(Side::kLeft), r = static_cast<int>(Side::kRight);
    fk[l] = leg({0.1f, 0.9f, 0.0f}, {0.1f, 0.47f, 0.03f}, {0.1f, 0.08f, 0.0f});
    fk[r] = leg({-0.1f, 0.9f, 0.0f}, {0.0f, 0.5f, 0.1f}, {0.08f, 0.12f, 0.05f});
    for (int s = 0; s < kSideCount; ++s) {
      in[s].lock = {fk[s].foot.translation, fk[s].foot.rotation, fk[s].foot.rotation};
      in[s].fk_source_rotation = fk[s].foot.rotation;
      in[s].tip_local = fk[s].tip - fk[s].foot.translation;
    }
    in[l].phase.phase = FootPhase::kSupporting;
    in[r].phase.phase = right_phase;
  }

  LegRepair repaired() {
    LegRepair rep;
    EXPECT_TRUE(repair_legs(fk, in, 0.97f, 0.0f, Vec3(0.0f, 0.0f, 1.0f), &rep).ok());
    return rep;
  }
  float gap(LegRepair* rep, float clearance, int iterations) {
    return keep_legs_apart(fk, in, radii, clearance, iterations, 0.97f, Vec3(0.0f, 0.0f, 1.0f),
                           rep);
  }
};

TEST(KeepLegsApart, PushesTheSwingingFootOutOfThePlantedLeg) {
  CrossedLegs legs(FootPhase::kFlying);
  LegRepair rep = legs.repaired();
  LegRepair untouched = rep;
  const float before = legs.gap(&untouched, 0.02f, 0);  // measure only
  ASSERT_LT(before, 0.0f) << "the crossing pose must interpenetrate";
  const float after = legs.gap(&rep, 0.02f, 3);
  EXPECT_GE(after, 0.0f);
  EXPECT_GT(after, 0.015f);  // close to the 2 cm asked for
  const int l = static_cast<int>(Side::kLeft), r = static_cast<int>(Side::kRight);
  // The planted leg is untouched; the swinging foot moved sideways only,
  // towards its own side (-X: away from the left leg).
  EXPECT_EQ(rep.leg[l].ankle, untouched.leg[l].ankle);
  EXPECT_EQ(rep.goal[l].position, untouched.goal[l].position);
  EXPECT_FLOAT_EQ(rep.goal[r].position.y, untouched.goal[r].position.y);
  EXPECT_LT(rep.goal[r].position.x, untouched.goal[r].position.x - 0.01f);
}

// A swinging foot passing the planted leg, from behind it to ahead of it,
// as in a sharp turn: pushed along the hips' line only, so the push never
// flips between backward and forward as the closest points pass each other
// (along their normal, the foot went 22 cm forward in one tick).
TEST(KeepLegsApart, APassingFootIsPushedSidewaysAllTheWay) {
  const int r = static_cast<int>(Side::kRight);
  float worst_forward = 0.0f, smallest_after = 1e9f;
  int pushed = 0;
  for (int k = 0; k <= 20; ++k) {
    CrossedLegs legs(FootPhase::kFlying);
    const float z = -0.2f + 0.02f * static_cast<float>(k);  // the swinging ankle, behind to ahead
    legs.fk[r].lower.translation = {0.0f, 0.5f, 0.5f * z + 0.05f};
    legs.fk[r].foot.translation = {0.08f, 0.12f, z};
    legs.fk[r].tip = legs.fk[r].foot.translation + Vec3(0.0f, -0.05f, 0.15f);
    legs.in[r].lock = {legs.fk[r].foot.translation, legs.fk[r].foot.rotation,
                       legs.fk[r].foot.rotation};
    legs.in[r].tip_local = legs.fk[r].tip - legs.fk[r].foot.translation;
    LegRepair rep = legs.repaired();
    const LegRepair before = rep;
    const float after = legs.gap(&rep, 0.02f, 3);
    const Vec3 moved = rep.goal[r].position - before.goal[r].position;
    if (glm::length(moved) > 1e-4f) {
      ++pushed;
      smallest_after = std::min(smallest_after, after);
    }
    worst_forward = std::max(worst_forward, std::abs(moved.z));
    EXPECT_LE(moved.x, 0.0f) << "z " << z << ": towards the swinging leg's own side (-X)";
  }
  EXPECT_GE(pushed, 5) << "the passing legs must touch somewhere";
  EXPECT_LT(worst_forward, 1e-6f) << "the push has no forward or backward part";
  EXPECT_GE(smallest_after, 0.0f);
}

// A toe held to its lift gives way as the leg runs out of reach: the goal
// slides toward the animated foot until the leg reaches it, instead of
// leaving the leg short (an IK miss); the same for the offset a lifted foot
// carries into the air. Without hold_to_lift nothing slides.
TEST(RepairLegs, AHeldToeAndACarriedOffsetGiveWayToTheLegsReach) {
  for (FootPhase phase : {FootPhase::kDeparting, FootPhase::kFlying}) {
    SCOPED_TRACE(static_cast<int>(phase));
    CrossedLegs legs(phase);
    const int r = static_cast<int>(Side::kRight);
    legs.in[r].phase.progress = 0.9f;
    // The right leg bent as its animation has it (its foot 0.6 m below the
    // hip, the leg 0.72 m long), clear of the left leg.
    legs.fk[r].lower.translation = {-0.12f, 0.6f, 0.2f};
    legs.fk[r].foot.translation = {-0.15f, 0.3f, 0.0f};
    legs.fk[r].tip = legs.fk[r].foot.translation + Vec3(0.0f, -0.05f, 0.15f);
    legs.in[r].tip_local = legs.fk[r].tip - legs.fk[r].foot.translation;
    // Held (or carried) 60 cm behind: out of reach (0.85 m from the hip);
    // the leg reaches it again about 36 cm behind.
    const Vec3 far = legs.fk[r].foot.translation + Vec3(0.0f, 0.0f, -0.6f);
    if (phase == FootPhase::kDeparting) {
      legs.in[r].lock = {far, legs.fk[r].foot.rotation, legs.fk[r].foot.rotation};
    } else {
      legs.in[r].air_offset = far - legs.fk[r].foot.translation;
    }
    legs.in[r].hold_to_lift = true;
    LegRepair rep = legs.repaired();
    EXPECT_LT(rep.leg[r].residual, 1e-3f) << "the leg reaches its (slid) goal";
    EXPECT_GT(rep.goal[r].position.z, far.z + 0.05f) << "the goal slid toward the animation";
    EXPECT_LT(rep.goal[r].position.z, legs.fk[r].foot.translation.z - 0.05f)
        << "but only as far as the reach needs";
  }
  // The bake's rule (no hold): a Departing goal out of reach stays, and the
  // leg falls short of it.
  CrossedLegs legs(FootPhase::kDeparting);
  const int r = static_cast<int>(Side::kRight);
  legs.in[r].phase.progress = 0.1f;
  legs.fk[r].lower.translation = {-0.12f, 0.6f, 0.2f};
  legs.fk[r].foot.translation = {-0.15f, 0.3f, 0.0f};
  legs.in[r].lock = {legs.fk[r].foot.translation + Vec3(0.0f, 0.0f, -0.6f),
                     legs.fk[r].foot.rotation, legs.fk[r].foot.rotation};
  LegRepair rep = legs.repaired();
  EXPECT_GT(rep.leg[r].residual, 0.05f);
}

// Knees that touch with the feet apart: the foot must move further than
// the shortfall, since the knee moves only by its share of the hip-to-ankle
// length. Measured: -3.8 cm before, +3.1 cm after one pass (pushing by the
// shortfall alone left the knees 1.5 mm inside each other).
TEST(KeepLegsApart, AKneeContactResolvesInOnePass) {
  CrossedLegs legs(FootPhase::kFlying);
  const int r = static_cast<int>(Side::kRight);
  legs.fk[r].lower.translation = {0.0f, 0.5f, 0.05f};
  legs.fk[r].foot.translation = {-0.12f, 0.12f, 0.05f};
  legs.fk[r].tip = legs.fk[r].foot.translation + Vec3(0.0f, -0.05f, 0.15f);
  legs.in[r].lock = {legs.fk[r].foot.translation, legs.fk[r].foot.rotation,
                     legs.fk[r].foot.rotation};
  legs.in[r].tip_local = legs.fk[r].tip - legs.fk[r].foot.translation;
  LegRepair rep = legs.repaired();
  LegRepair measured = rep;
  const float before = legs.gap(&measured, 0.02f, 0);
  ASSERT_LT(before, 0.0f) << "the knees must interpenetrate";
  const float after = legs.gap(&rep, 0.02f, 1);
  std::printf("knee contact: gap %.4f m before, %.4f m after one pass\n", before, after);
  EXPECT_GT(after, 0.015f);
}

TEST(KeepLegsApart, AlreadyClearLegsAreLeftAlone) {
  CrossedLegs legs(FootPhase::kFlying);
  const int r = static_cast<int>(Side::kRight);
  legs.fk[r].foot.translation = {-0.15f, 0.12f, 0.05f};
  legs.fk[r].lower.translation = {-0.12f, 0.5f, 0.1f};
  legs.fk[r].tip = legs.fk[r].foot.translation + Vec3(0.0f, -0.05f, 0.15f);
  LegRepair rep = legs.repaired();
  const LegRepair before = rep;
  EXPECT_GT(legs.gap(&rep, 0.02f, 3), 0.02f);
  EXPECT_EQ(rep.goal[r].position, before.goal[r].position);
}

TEST(KeepLegsApart, NeverMovesAPlantedLeg) {
  // Both feet planted (Supporting and Departing): nothing may move; the gap
  // is reported as it is.
  CrossedLegs legs(FootPhase::kDeparting);
  LegRepair rep = legs.repaired();
  const LegRepair before = rep;
  EXPECT_LT(legs.gap(&rep, 0.02f, 3), 0.0f);
  for (int s = 0; s < kSideCount; ++s) {
    EXPECT_EQ(rep.goal[s].position, before.goal[s].position);
    EXPECT_EQ(rep.leg[s].ankle, before.leg[s].ankle);
  }
}

TEST(KeepLegsApart, ALandingFootGivesWayToAPlantedOne) {
  CrossedLegs legs(FootPhase::kLanding);
  legs.in[static_cast<int>(Side::kRight)].phase.progress = 0.5f;
  LegRepair rep = legs.repaired();
  LegRepair probe = rep;
  ASSERT_LT(legs.gap(&probe, 0.0f, 0), 0.0f);
  EXPECT_GE(legs.gap(&rep, 0.01f, 3), 0.0f);
}

// Which leg keep_legs_apart() (and the controller's early-out) may move.
TEST(KeepLegsApart, LegToMove) {
  using P = FootPhase;
  auto move = [](P left, P right) {
    FootGoalInput in[kSideCount];
    in[static_cast<int>(Side::kLeft)].phase.phase = left;
    in[static_cast<int>(Side::kRight)].phase.phase = right;
    return leg_to_move(in);
  };
  const int l = static_cast<int>(Side::kLeft), r = static_cast<int>(Side::kRight);
  EXPECT_EQ(move(P::kFlying, P::kSupporting), l);
  EXPECT_EQ(move(P::kDeparting, P::kFlying), r);
  EXPECT_EQ(move(P::kFlying, P::kLanding), l);   // the one in the air first
  EXPECT_EQ(move(P::kSupporting, P::kLanding), r);
  EXPECT_EQ(move(P::kLanding, P::kDeparting), l);
  EXPECT_EQ(move(P::kSupporting, P::kDeparting), -1);  // both planted
  EXPECT_EQ(move(P::kLanding, P::kLanding), -1);
  // Both in the air (a flight phase): the one further into its swing, which
  // aims at its landing.
  FootGoalInput air[kSideCount];
  air[l].phase = {P::kFlying, 0.1f, 0.0f};
  air[r].phase = {P::kFlying, 0.8f, 0.0f};
  EXPECT_EQ(leg_to_move(air), r);
  air[l].phase.progress = 0.9f;
  EXPECT_EQ(leg_to_move(air), l);
}

// A goal the animated leg already reaches is returned as the animation
// (no IK solve); a goal a hair away goes through the IK and lands within
// round-off of the same pose.
TEST(SolveLeg, GoalAtTheAnimatedFootKeepsTheAnimation) {
  CrossedLegs legs(FootPhase::kFlying);
  const LegPose& fk = legs.fk[static_cast<int>(Side::kRight)];
  const FootTarget at{fk.foot.translation, fk.foot.rotation};
  LegSolve same, near;
  ASSERT_TRUE(solve_leg(fk, at, 0.97f, Vec3(0.0f, 0.0f, 1.0f), &same).ok());
  EXPECT_EQ(same.knee, fk.lower.translation);
  EXPECT_EQ(same.ankle, fk.foot.translation);
  EXPECT_EQ(same.tip, fk.tip);
  EXPECT_EQ(same.upper_rotation, fk.upper.rotation);
  EXPECT_EQ(same.lower_rotation, fk.lower.rotation);
  EXPECT_EQ(same.residual, 0.0f);
  EXPECT_TRUE(same.reached);
  const FootTarget hair{fk.foot.translation + Vec3(1e-6f, 0.0f, 0.0f), fk.foot.rotation};
  ASSERT_TRUE(solve_leg(fk, hair, 0.97f, Vec3(0.0f, 0.0f, 1.0f), &near).ok());
  EXPECT_LT(glm::length(near.knee - same.knee), 1e-5f);
  EXPECT_LT(glm::length(near.ankle - same.ankle), 1e-5f);
  EXPECT_GT(std::abs(glm::dot(near.upper_rotation, same.upper_rotation)), 1.0f - 1e-6f);
  EXPECT_GT(std::abs(glm::dot(near.lower_rotation, same.lower_rotation)), 1.0f - 1e-6f);
}

// A nearly straight animated knee whose slight bend turns from sideways
// to 40 degrees off it between two ticks (as a leg swings through straight),
// with a goal 9 cm above the animated ankle (a swinging foot that carries
// its repair): the solved knee, bent far more than the animation's, moves
// by little more than the animated one, instead of swinging with the
// bend's noise (7 cm in one tick on CesiumMan before the pole's forward
// floor grew with the bend the goal needs).
TEST(SolveLeg, ANearlyStraightKneeKeepsItsPlaneUnderAFarGoal) {
  constexpr float kDeg = kPi / 180.0f;
  auto solved_knee = [](float bend_deg) {
    const float a = bend_deg * kDeg;
    LegPose fk;
    fk.upper.translation = Vec3(0.0f, 0.9f, 0.0f);
    fk.lower.translation = Vec3(0.008f * std::cos(a), 0.5f, 0.008f * std::sin(a));
    fk.foot.translation = Vec3(0.0f, 0.1f, 0.0f);
    fk.tip = fk.foot.translation + Vec3(0.0f, -0.05f, 0.15f);
    const FootTarget goal{fk.foot.translation + Vec3(0.0f, 0.09f, 0.0f), fk.foot.rotation};
    LegSolve out;
    EXPECT_TRUE(solve_leg(fk, goal, 0.97f, Vec3(0.0f, 0.0f, 1.0f), &out).ok());
    EXPECT_LT(out.residual, 1e-4f);
    return std::pair(out.knee, fk.lower.translation);
  };
  const auto [k0, fk0] = solved_knee(0.0f);
  const auto [k1, fk1] = solved_knee(40.0f);
  std::printf("[ measure ] animated knee moved %.1f mm, solved knee %.1f mm\n",
              1000.0f * glm::length(fk1 - fk0), 1000.0f * glm::length(k1 - k0));
  EXPECT_LT(glm::length(k1 - k0), 4.0f * glm::length(fk1 - fk0));
  // The knee bends forward, the way the body faces.
  EXPECT_GT(k0.z, 0.05f);
}

}  // namespace
}  // namespace gait
