#include "gait/runtime/two_bone_ik.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "gait/core/fk.h"
#include "gait/core/skeleton.h"

namespace gait {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// A posed leg: hip, knee, ankle and a pole in front of the knee.
struct Leg {
  Vec3 hip, knee, ankle, pole;
  float upper() const { return glm::length(knee - hip); }
  float lower() const { return glm::length(ankle - knee); }
  float reach() const { return upper() + lower(); }
};

// Thigh straight down from the hip, knee bent by `bend` radians so the knee
// points +Z; the pole is the knee plus 0.3 m along the knee's forward.
Leg canonical_leg(float upper = 0.45f, float lower = 0.43f, float bend = 0.3f) {
  Leg l;
  l.hip = Vec3(0.0f, 0.95f, 0.0f);
  l.knee = l.hip + Vec3(0.0f, -upper, 0.0f);
  l.ankle = l.knee + lower * Vec3(0.0f, -std::cos(bend), -std::sin(bend));
  const Vec3 axis = glm::normalize(l.ankle - l.hip);
  const Vec3 k = l.knee - l.hip;
  l.pole = l.knee + 0.3f * glm::normalize(k - axis * glm::dot(k, axis));
  return l;
}

struct Solve {
  Quat start_correction{1, 0, 0, 0};
  Quat mid_correction{1, 0, 0, 0};
  float residual = -1.0f;
  bool reached = false;
  Status status;
  // Positions after applying the corrections, computed here from the
  // documented contract (not with the library's helper).
  Vec3 knee, ankle;
};

TwoBoneIkJob make_job(const Leg& leg, const Vec3& target, Solve& out) {
  TwoBoneIkJob job;
  job.start.translation = leg.hip;
  job.mid.translation = leg.knee;
  job.end.translation = leg.ankle;
  job.target = target;
  job.pole = leg.pole;
  job.start_correction = &out.start_correction;
  job.mid_correction = &out.mid_correction;
  job.residual = &out.residual;
  job.reached = &out.reached;
  return job;
}

Solve solve(const TwoBoneIkJob& job) {
  Solve out;
  TwoBoneIkJob j = job;
  j.start_correction = &out.start_correction;
  j.mid_correction = &out.mid_correction;
  j.residual = &out.residual;
  j.reached = &out.reached;
  out.status = j.run();
  const Vec3 s = job.start.translation;
  out.knee = s + out.start_correction * (job.mid.translation - s);
  out.ankle = out.knee + (out.mid_correction * out.start_correction) *
                             (job.end.translation - job.mid.translation);
  return out;
}

Solve solve(const Leg& leg, const Vec3& target, float soft_start = 0.97f,
            float weight = 1.0f) {
  Solve unused;
  TwoBoneIkJob job = make_job(leg, target, unused);
  job.soft_start = soft_start;
  job.weight = weight;
  return solve(job);
}

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (;;) {
    const Vec3 v(n(rng), n(rng), n(rng));
    const float len = glm::length(v);
    if (len > 1e-3f) return v / len;
  }
}

// A leg of random proportions, bend, orientation and place.
Leg random_leg(std::mt19937& rng) {
  std::uniform_real_distribution<float> len(0.3f, 0.5f), bend(0.15f, 1.4f),
      pos(-3.0f, 3.0f), ang(0.0f, 2.0f * kPi);
  Leg l = canonical_leg(len(rng), len(rng), bend(rng));
  const Quat q = glm::angleAxis(ang(rng), random_unit(rng));
  const Vec3 at(pos(rng), pos(rng), pos(rng));
  const Vec3 hip = l.hip;
  for (Vec3* p : {&l.hip, &l.knee, &l.ankle, &l.pole}) {
    *p = at + q * (*p - hip);
  }
  return l;
}

// Pole direction seen from the hip, perpendicular to the hip->target line.
Vec3 pole_perpendicular(const Leg& leg, const Vec3& target) {
  const Vec3 u = glm::normalize(target - leg.hip);
  const Vec3 w = leg.pole - leg.hip;
  return w - u * glm::dot(w, u);
}

TEST(TwoBoneIk, ReachesReachableTargetsAndKeepsBoneLengths) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> r01(0.0f, 1.0f);
  int tested = 0;
  while (tested < 400) {
    const Leg leg = random_leg(rng);
    const Vec3 target =
        leg.ankle + random_unit(rng) * (0.25f * std::cbrt(r01(rng)));
    const float dist = glm::length(target - leg.hip);
    if (dist > 0.96f * leg.reach() ||
        dist < std::abs(leg.upper() - leg.lower()) + 0.02f) {
      continue;
    }
    if (glm::length(pole_perpendicular(leg, target)) <
        0.2f * glm::length(leg.pole - leg.hip)) {
      continue;  // keep the pole well away from the target line here
    }
    ++tested;
    const Solve r = solve(leg, target);
    ASSERT_TRUE(r.status.ok()) << r.status.to_string();
    EXPECT_TRUE(r.reached);
    EXPECT_LT(glm::length(r.ankle - target), 1e-4f) << "case " << tested;
    EXPECT_LT(r.residual, 1e-4f);
    EXPECT_NEAR(r.residual, glm::length(r.ankle - target), 1e-5f);
    EXPECT_NEAR(glm::length(r.knee - leg.hip), leg.upper(), 1e-5f);
    EXPECT_NEAR(glm::length(r.ankle - r.knee), leg.lower(), 1e-5f);
  }
}

TEST(TwoBoneIk, KneeInPolePlaneOnPoleSide) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> r01(0.0f, 1.0f);
  int tested = 0;
  while (tested < 400) {
    const Leg leg = random_leg(rng);
    const Vec3 target =
        leg.ankle + random_unit(rng) * (0.25f * std::cbrt(r01(rng)));
    const float dist = glm::length(target - leg.hip);
    if (dist > 0.96f * leg.reach() ||
        dist < std::abs(leg.upper() - leg.lower()) + 0.02f) {
      continue;
    }
    const Vec3 side = pole_perpendicular(leg, target);
    if (glm::length(side) < 0.2f * glm::length(leg.pole - leg.hip)) continue;
    ++tested;
    const Solve r = solve(leg, target);
    ASSERT_TRUE(r.status.ok());
    const Vec3 n =
        glm::normalize(glm::cross(target - leg.hip, leg.pole - leg.hip));
    EXPECT_LT(std::abs(glm::dot(r.knee - leg.hip, n)), 1e-4f)
        << "knee out of the (start, target, pole) plane, case " << tested;
    // The knee's offset from the hip->target line points toward the pole.
    const Vec3 u = glm::normalize(target - leg.hip);
    const Vec3 k = r.knee - leg.hip;
    const Vec3 k_off = k - u * glm::dot(k, u);
    EXPECT_GT(glm::dot(k_off, glm::normalize(side)), 0.5f * glm::length(k_off))
        << "knee on the wrong side of the target line, case " << tested;
  }
}

// The knee is a hinge: start's correction carries the posed bend-plane
// normal onto the new one, and mid's correction turns about it only.
TEST(TwoBoneIk, KneeTurnsOnlyAboutItsHinge) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200;) {
    const Leg leg = random_leg(rng);
    const Vec3 target = leg.ankle + random_unit(rng) * 0.15f;
    // Keep the solved knee visibly bent, so its hinge is defined.
    const float dist = glm::length(target - leg.hip);
    if (dist > 0.95f * leg.reach() ||
        dist < std::abs(leg.upper() - leg.lower()) + 0.05f) {
      continue;
    }
    ++i;
    const Solve r = solve(leg, target, 1.0f);
    ASSERT_TRUE(r.status.ok());
    const Vec3 hinge_old =
        glm::normalize(glm::cross(leg.knee - leg.hip, leg.ankle - leg.knee));
    const Vec3 hinge_new =
        glm::normalize(glm::cross(r.knee - leg.hip, r.ankle - r.knee));
    EXPECT_GT(glm::dot(r.start_correction * hinge_old, hinge_new), 1.0f - 1e-4f)
        << "case " << i;
    const Vec3 axis(r.mid_correction.x, r.mid_correction.y, r.mid_correction.z);
    if (glm::length(axis) > 1e-3f) {
      EXPECT_GT(std::abs(glm::dot(glm::normalize(axis), hinge_new)),
                1.0f - 1e-4f)
          << "case " << i;
    }
  }
}

TEST(TwoBoneIk, UnreachableTargetPointsLegAtIt) {
  const Leg leg = canonical_leg();
  const Vec3 dir = glm::normalize(Vec3(0.3f, -1.0f, 0.4f));
  const float dist = leg.reach() + 0.2f;
  const Vec3 target = leg.hip + dir * dist;

  // Without softening: exactly straight, exactly the distance beyond reach.
  const Solve hard = solve(leg, target, 1.0f);
  ASSERT_TRUE(hard.status.ok());
  EXPECT_FALSE(hard.reached);
  EXPECT_NEAR(hard.residual, dist - leg.reach(), 1e-5f);
  EXPECT_GT(glm::dot(glm::normalize(hard.ankle - leg.hip), dir), 1.0f - 1e-6f);
  EXPECT_GT(glm::dot(glm::normalize(hard.knee - leg.hip), dir), 1.0f - 1e-6f);

  // Soft IK leaves the leg a hair short of straight: the residual exceeds the
  // distance beyond reach by at most the softening band's share.
  const Solve soft = solve(leg, target);
  ASSERT_TRUE(soft.status.ok());
  EXPECT_FALSE(soft.reached);
  EXPECT_GE(soft.residual, dist - leg.reach() - 1e-6f);
  EXPECT_LT(soft.residual, dist - leg.reach() + 1e-3f);
  EXPECT_GT(glm::dot(glm::normalize(soft.ankle - leg.hip), dir), 1.0f - 1e-6f);
}

TEST(TwoBoneIk, TargetInsideMinimumReachIsUnreachable) {
  const Leg leg = canonical_leg(0.5f, 0.3f, 0.4f);
  const Vec3 dir = glm::normalize(Vec3(0.0f, -1.0f, 0.2f));
  const Vec3 target = leg.hip + dir * 0.1f;  // |upper - lower| = 0.2
  const Solve r = solve(leg, target, 1.0f);
  ASSERT_TRUE(r.status.ok());
  EXPECT_FALSE(r.reached);
  EXPECT_NEAR(r.residual, 0.1f, 1e-4f);  // folded fully: ankle 0.2 from hip
  EXPECT_GT(glm::dot(glm::normalize(r.ankle - leg.hip), dir), 1.0f - 1e-4f);
}

TEST(TwoBoneIk, TargetAtHipGivesFiniteFoldedLeg) {
  const Leg leg = canonical_leg(0.45f, 0.40f, 0.5f);
  const Solve r = solve(leg, leg.hip);
  ASSERT_TRUE(r.status.ok());
  EXPECT_FALSE(r.reached);
  for (const Quat& q : {r.start_correction, r.mid_correction}) {
    EXPECT_TRUE(std::isfinite(q.w) && std::isfinite(q.x) &&
                std::isfinite(q.y) && std::isfinite(q.z));
    EXPECT_NEAR(glm::length(q), 1.0f, 1e-5f);
  }
  EXPECT_NEAR(r.residual, 0.05f, 1e-4f);  // as close as the bones fold
  EXPECT_NEAR(glm::length(r.knee - leg.hip), leg.upper(), 1e-5f);
  // The folded leg still points where the ankle pointed.
  EXPECT_GT(glm::dot(glm::normalize(r.ankle - leg.hip),
                     glm::normalize(leg.ankle - leg.hip)),
            1.0f - 1e-4f);
}

TEST(TwoBoneIkSoft, ResidualGrowsSmoothlyPastSoftStart) {
  const Leg leg = canonical_leg();
  const float reach = leg.reach();
  const float soft_start = 0.97f;
  const Vec3 dir = glm::normalize(Vec3(0.1f, -1.0f, 0.25f));
  const int steps = 600;
  const float from = 0.90f * reach, to = 1.10f * reach;
  const float step = (to - from) / steps;
  const auto sweep = [&](float soft, float* max_residual_step,
                         float* max_knee_step, float* residual_at_reach,
                         bool* monotone, bool* zero_before) {
    *max_residual_step = 0.0f;
    *max_knee_step = 0.0f;
    *monotone = true;
    *zero_before = true;
    float prev_res = 0.0f;
    Vec3 prev_knee(0.0f);
    for (int i = 0; i <= steps; ++i) {
      const float d = from + step * i;
      const Solve r = solve(leg, leg.hip + dir * d, soft);
      ASSERT_TRUE(r.status.ok());
      if (d <= soft * reach && r.residual > 1e-5f) *zero_before = false;
      if (std::abs(d - reach) <= 0.5f * step) *residual_at_reach = r.residual;
      if (i > 0) {
        if (r.residual < prev_res - 1e-6f) *monotone = false;
        *max_residual_step =
            std::max(*max_residual_step, std::abs(r.residual - prev_res));
        *max_knee_step =
            std::max(*max_knee_step, glm::length(r.knee - prev_knee));
      }
      prev_res = r.residual;
      prev_knee = r.knee;
    }
  };
  float res_step, knee_step, at_reach = -1.0f;
  bool monotone, zero_before;
  sweep(soft_start, &res_step, &knee_step, &at_reach, &monotone, &zero_before);
  EXPECT_TRUE(zero_before) << "softening started before soft_start";
  EXPECT_TRUE(monotone);
  // d(residual)/d(distance) is in [0, 1]: no jump.
  EXPECT_LE(res_step, step + 1e-6f);
  // At full reach the documented curve leaves (1 - soft_start) * L / e.
  EXPECT_NEAR(at_reach, (1.0f - soft_start) * reach / std::exp(1.0f), 2e-4f);
  // The knee moves at a bounded rate as the leg straightens...
  EXPECT_LT(knee_step, 3.0f * step);

  // ...whereas without softening it snaps (the test can tell the two apart).
  float hard_knee_step;
  sweep(1.0f, &res_step, &hard_knee_step, &at_reach, &monotone, &zero_before);
  EXPECT_GT(hard_knee_step, 3.0f * step);
}

// Sweep the target on an arc in front of the leg, through the hip->knee line
// and the hip->pole line (exactly and with a near miss): the knee moves
// continuously and stays on the side the leg is bent to.
TEST(TwoBoneIk, KneeDoesNotFlipAcrossHipKneeAndHipPoleLines) {
  const Leg leg = canonical_leg(0.45f, 0.43f, 0.25f);
  const Vec3 hinge = glm::normalize(
      glm::cross(leg.knee - leg.hip, leg.ankle - leg.knee));  // +X
  const float radius = 0.8f;
  for (const float lateral : {0.0f, 0.004f, -0.01f, 0.02f, 0.05f, -0.12f}) {
    const int steps = 2000;
    const float a0 = -0.4f, a1 = 1.4f;  // radians forward from straight down
    const float target_step = radius * (a1 - a0) / steps;
    Vec3 prev(0.0f);
    float max_step = 0.0f;
    for (int i = 0; i <= steps; ++i) {
      const float a = a0 + (a1 - a0) * i / steps;
      const Vec3 target =
          leg.hip + Vec3(lateral, -radius * std::cos(a), radius * std::sin(a));
      const Solve r = solve(leg, target);
      ASSERT_TRUE(r.status.ok());
      const Vec3 u = glm::normalize(target - leg.hip);
      EXPECT_GT(glm::dot(r.knee - leg.hip, glm::cross(u, hinge)), 0.05f)
          << "knee flipped at angle " << a << ", lateral " << lateral;
      if (i > 0) max_step = std::max(max_step, glm::length(r.knee - prev));
      prev = r.knee;
    }
    // Where the target passes the pole the knee swings quickly but stays
    // continuous; a flip would move it by ~2 * 0.18 m in one step (~500x).
    EXPECT_LT(max_step, 8.0f * target_step) << "lateral " << lateral;
  }
}

TEST(TwoBoneIk, PoleOnTargetLineKeepsPreviousBendPlane) {
  const Leg leg = canonical_leg(0.45f, 0.43f, 0.5f);
  const Vec3 hinge =
      glm::normalize(glm::cross(leg.knee - leg.hip, leg.ankle - leg.knee));
  // Targets in the posed bend plane, in front of and behind the ankle.
  for (const Vec3 target : {leg.ankle + Vec3(0.0f, 0.1f, 0.15f),
                            leg.ankle + Vec3(0.0f, 0.12f, -0.1f)}) {
    for (const float along : {0.0f, 0.5f, 2.0f}) {  // 0: pole at the hip
      Leg l = leg;
      l.pole = leg.hip + along * (target - leg.hip);
      const Solve r = solve(l, target);
      ASSERT_TRUE(r.status.ok());
      EXPECT_LT(glm::length(r.ankle - target), 1e-4f);
      EXPECT_LT(std::abs(glm::dot(r.knee - leg.hip, hinge)), 1e-4f)
          << "knee left the posed bend plane (pole along " << along << ")";
      const Vec3 u = glm::normalize(target - leg.hip);
      EXPECT_GT(glm::dot(r.knee - leg.hip, glm::cross(u, hinge)), 0.05f)
          << "knee changed side (pole along " << along << ")";
    }
  }
}

// The thigh's whole turn (the start correction's angle) and the part of it
// that swings its direction, in radians: the rest is twist about itself.
struct ThighTurn {
  float turn, swing;
};
ThighTurn thigh_turn(const Leg& leg, const Solve& r) {
  return {2.0f * std::acos(std::min(1.0f, std::abs(r.start_correction.w))),
          std::acos(std::min(1.0f, glm::dot(glm::normalize(r.knee - leg.hip),
                                            glm::normalize(leg.knee - leg.hip))))};
}

TEST(TwoBoneIk, StraightPosedKneeBendsTowardPole) {
  Leg leg = canonical_leg(0.45f, 0.43f, 0.0f);
  leg.pole = leg.knee + Vec3(0.0f, 0.0f, 0.3f);
  const Vec3 target = leg.ankle + Vec3(0.0f, 0.2f, 0.05f);
  const Solve r = solve(leg, target);
  ASSERT_TRUE(r.status.ok());
  EXPECT_LT(glm::length(r.ankle - target), 1e-4f);
  EXPECT_GT(r.knee.z - leg.hip.z, 0.1f);  // knee forward, toward the pole
  EXPECT_LT(std::abs(r.knee.x), 1e-4f);
}

// Mocap stance knees are often a degree or two past straight. The knee then
// counts as bent by a negative angle about its own hinge: it bends forward
// toward the pole, and the thigh does not spin half a turn to get there.
TEST(TwoBoneIk, HyperextendedKneeBendsForwardWithoutTwistingThigh) {
  Leg leg = canonical_leg(0.45f, 0.43f, -0.03f);  // knee 1.7 deg backward
  leg.pole = leg.knee + Vec3(0.0f, 0.0f, 0.3f);
  const Vec3 target = leg.ankle + Vec3(0.0f, 0.15f, 0.0f);
  const Solve r = solve(leg, target);
  ASSERT_TRUE(r.status.ok());
  EXPECT_LT(glm::length(r.ankle - target), 1e-4f);
  EXPECT_GT(r.knee.z - leg.hip.z, 0.05f);
  // The thigh's whole turn is (nearly) just the swing of its direction: no
  // twist about itself (a wrong hinge sign would add half a turn).
  const ThighTurn t = thigh_turn(leg, r);
  EXPECT_LT(t.turn, t.swing + 0.05f)
      << "thigh turned by " << t.turn << " rad for a swing of " << t.swing;
}

// A knee a fraction of a degree from straight, bent sideways (its hinge
// axis then points forward: noise of the joint positions, not the knee's
// real axis), and a goal that asks the knee to bend toward the pole: the
// thigh swings, it does not twist by the quarter turn that maps that noisy
// hinge onto the new one (CesiumMan's thigh turned 55 degrees in one tick
// as its leg passed straight at heel strike).
TEST(TwoBoneIk, NearlyStraightKneeDoesNotTwistTheThighByItsNoisyHinge) {
  for (const float side : {0.001f, 0.002f, 0.004f}) {  // m off the hip-ankle line: 0.25-1 deg
    Leg leg = canonical_leg(0.45f, 0.43f, 0.0f);
    leg.knee.x += side;
    leg.pole = leg.knee + Vec3(0.0f, 0.0f, 0.3f);
    const Vec3 target = leg.ankle + Vec3(0.0f, 0.1f, 0.0f);
    const Solve r = solve(leg, target);
    ASSERT_TRUE(r.status.ok());
    EXPECT_LT(glm::length(r.ankle - target), 1e-4f);
    EXPECT_GT(r.knee.z - leg.hip.z, 0.05f) << side;  // toward the pole
    const ThighTurn t = thigh_turn(leg, r);
    EXPECT_LT(t.turn, t.swing + 0.15f)
        << side << " m: the thigh turned by " << t.turn << " rad for a swing of " << t.swing;
  }
}

TEST(TwoBoneIk, WeightZeroLeavesPoseUnchanged) {
  const Leg leg = canonical_leg();
  const Vec3 target = leg.ankle + Vec3(0.05f, 0.2f, 0.1f);
  const Solve r = solve(leg, target, 0.97f, 0.0f);
  ASSERT_TRUE(r.status.ok());
  EXPECT_EQ(r.start_correction, Quat(1, 0, 0, 0));
  EXPECT_EQ(r.mid_correction, Quat(1, 0, 0, 0));
  EXPECT_NEAR(r.residual, glm::length(target - leg.ankle), 1e-6f);

  const Solve half = solve(leg, target, 0.97f, 0.5f);
  const Solve full = solve(leg, target, 0.97f, 1.0f);
  ASSERT_TRUE(half.status.ok() && full.status.ok());
  EXPECT_LT(half.residual, r.residual);
  EXPECT_GT(half.residual, full.residual + 0.01f);
}

TEST(TwoBoneIk, OptionalOutputsMayBeNull) {
  const Leg leg = canonical_leg();
  Quat cs, cm;
  TwoBoneIkJob job;
  job.start.translation = leg.hip;
  job.mid.translation = leg.knee;
  job.end.translation = leg.ankle;
  job.target = leg.ankle + Vec3(0.0f, 0.1f, 0.0f);
  job.pole = leg.pole;
  job.start_correction = &cs;
  job.mid_correction = &cm;
  ASSERT_TRUE(job.run().ok());
  const Vec3 knee = leg.hip + cs * (leg.knee - leg.hip);
  const Vec3 ankle = knee + (cm * cs) * (leg.ankle - leg.knee);
  EXPECT_LT(glm::length(ankle - job.target), 1e-4f);
}

// ---- Invalid inputs: each its own test, outputs left untouched -------------

class TwoBoneIkValidate : public ::testing::Test {
 protected:
  void SetUp() override {
    const Leg leg = canonical_leg();
    job_.start.translation = leg.hip;
    job_.mid.translation = leg.knee;
    job_.end.translation = leg.ankle;
    job_.target = leg.ankle + Vec3(0.0f, 0.1f, 0.0f);
    job_.pole = leg.pole;
    job_.start_correction = &cs_;
    job_.mid_correction = &cm_;
    job_.residual = &residual_;
    job_.reached = &reached_;
    ASSERT_TRUE(job_.validate().ok());
  }
  // run() fails with `code`, names `field`, and writes nothing.
  void expect_failure(StatusCode code, const std::string& field) {
    const Quat sentinel(0.5f, 0.5f, 0.5f, 0.5f);
    cs_ = cm_ = sentinel;
    residual_ = 123.0f;
    reached_ = true;
    const Status v = job_.validate();
    const Status st = job_.run();
    EXPECT_EQ(v.code(), code) << v.to_string();
    EXPECT_EQ(st.code(), code) << st.to_string();
    EXPECT_NE(st.message().find(field), std::string::npos) << st.to_string();
    EXPECT_EQ(cs_, sentinel);
    EXPECT_EQ(cm_, sentinel);
    EXPECT_EQ(residual_, 123.0f);
    EXPECT_TRUE(reached_);
  }
  TwoBoneIkJob job_;
  Quat cs_, cm_;
  float residual_ = 0.0f;
  bool reached_ = false;
};

TEST_F(TwoBoneIkValidate, NanTarget) {
  job_.target.y = kNan;
  expect_failure(StatusCode::kInvalidArgument, "target");
}
TEST_F(TwoBoneIkValidate, InfinitePole) {
  job_.pole.x = kInf;
  expect_failure(StatusCode::kInvalidArgument, "pole");
}
TEST_F(TwoBoneIkValidate, NanStartTranslation) {
  job_.start.translation.z = kNan;
  expect_failure(StatusCode::kInvalidArgument, "start.translation");
}
TEST_F(TwoBoneIkValidate, NanMidRotation) {
  job_.mid.rotation.w = kNan;
  expect_failure(StatusCode::kInvalidArgument, "mid.rotation");
}
TEST_F(TwoBoneIkValidate, InfiniteEndTranslation) {
  job_.end.translation.x = -kInf;
  expect_failure(StatusCode::kInvalidArgument, "end.translation");
}
TEST_F(TwoBoneIkValidate, ZeroLengthUpperBone) {
  job_.mid.translation = job_.start.translation;
  expect_failure(StatusCode::kInvalidArgument, "upper bone");
}
TEST_F(TwoBoneIkValidate, ZeroLengthLowerBone) {
  job_.end.translation = job_.mid.translation + Vec3(0.0f, 1e-6f, 0.0f);
  expect_failure(StatusCode::kInvalidArgument, "lower bone");
}
TEST_F(TwoBoneIkValidate, NullStartCorrection) {
  job_.start_correction = nullptr;
  expect_failure(StatusCode::kInvalidArgument, "start_correction");
}
TEST_F(TwoBoneIkValidate, NullMidCorrection) {
  job_.mid_correction = nullptr;
  expect_failure(StatusCode::kInvalidArgument, "mid_correction");
}
TEST_F(TwoBoneIkValidate, NanSoftStart) {
  job_.soft_start = kNan;
  expect_failure(StatusCode::kInvalidArgument, "soft_start");
}
TEST_F(TwoBoneIkValidate, SoftStartAboveOne) {
  job_.soft_start = 1.5f;
  expect_failure(StatusCode::kOutOfRange, "soft_start");
}
TEST_F(TwoBoneIkValidate, NanWeight) {
  job_.weight = kNan;
  expect_failure(StatusCode::kInvalidArgument, "weight");
}
TEST_F(TwoBoneIkValidate, NegativeWeight) {
  job_.weight = -0.1f;
  expect_failure(StatusCode::kOutOfRange, "weight");
}

// ---- Helpers: local rotations and the kept foot orientation ----------------

// pelvis -> upper -> [twist] -> lower -> foot -> toe, with a posed walk-ish
// leg. With `twist` a thigh twist joint sits between upper and lower.
struct Rig {
  Skeleton skeleton;
  std::vector<Transform> local;
  int hips = 0, upper = 1, twist = -1, lower = 2, foot = 3, toe = 4;
};

Rig make_rig(bool twist) {
  Rig r;
  Skeleton& s = r.skeleton;
  const auto add = [&](const char* name, int parent, Vec3 offset, Quat rot) {
    s.names.push_back(name);
    s.parents.push_back(parent);
    Transform t;
    t.translation = offset;
    t.rotation = rot;
    s.rest.push_back(t);
    return s.joint_count() - 1;
  };
  const Vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  r.hips = add("hips", kNoJoint, Vec3(0.1f, 0.95f, 0.2f),
               glm::angleAxis(0.3f, y) * glm::angleAxis(0.05f, z));
  r.upper = add("upper", r.hips, Vec3(0.09f, -0.05f, 0.0f),
                glm::angleAxis(-0.4f, x) * glm::angleAxis(0.1f, z));
  int parent = r.upper;
  Vec3 knee_offset(0.0f, -0.45f, 0.0f);
  if (twist) {
    r.twist = add("twist", r.upper, Vec3(0.0f, -0.2f, 0.0f),
                  glm::angleAxis(0.35f, y));
    parent = r.twist;
    knee_offset = Vec3(0.0f, -0.25f, 0.0f);
  }
  r.lower = add("lower", parent, knee_offset, glm::angleAxis(0.6f, x));
  r.foot =
      add("foot", r.lower, Vec3(0.0f, -0.43f, 0.0f), glm::angleAxis(-0.2f, x));
  r.toe = add("toe", r.foot, Vec3(0.0f, -0.05f, 0.14f), Quat(1, 0, 0, 0));
  r.local = s.rest;
  return r;
}

void run_helper_case(bool twist) {
  Rig rig = make_rig(twist);
  std::vector<Transform> model(rig.local.size());
  ASSERT_TRUE(local_to_model(rig.skeleton, rig.local, model).ok());

  const Vec3 target = model[rig.foot].translation + Vec3(0.04f, 0.12f, 0.1f);
  const Quat desired_foot =
      glm::normalize(glm::angleAxis(0.25f, Vec3(0, 1, 0)) *
                     glm::angleAxis(0.1f, Vec3(1, 0, 0)));
  Quat cs, cm;
  float residual = -1.0f;
  TwoBoneIkJob job;
  job.start = model[rig.upper];
  job.mid = model[rig.lower];
  job.end = model[rig.foot];
  job.target = target;
  const Vec3 knee_fwd = model[rig.lower].rotation * Vec3(0, 0, 1);
  job.pole = model[rig.lower].translation + 0.3f * knee_fwd;
  job.start_correction = &cs;
  job.mid_correction = &cm;
  job.residual = &residual;
  ASSERT_TRUE(job.run().ok());
  ASSERT_LT(residual, 1e-4f);

  const int mid_parent = twist ? rig.twist : rig.upper;
  const TwoBoneIkRotations r = two_bone_ik_rotations(
      cs, cm, model[rig.hips].rotation, model[rig.upper].rotation,
      model[mid_parent].rotation, model[rig.lower].rotation);
  std::vector<Transform> local = rig.local;
  local[rig.upper].rotation = r.start_local;
  local[rig.lower].rotation = r.mid_local;
  local[rig.foot].rotation =
      local_rotation_for_model(r.mid_model, desired_foot);
  std::vector<Transform> after(local.size());
  ASSERT_TRUE(local_to_model(rig.skeleton, local, after).ok());

  EXPECT_LT(glm::length(after[rig.foot].translation - target), 1e-4f);
  EXPECT_GT(std::abs(glm::dot(after[rig.foot].rotation, desired_foot)),
            1.0f - 1e-6f);
  EXPECT_GT(std::abs(glm::dot(after[rig.upper].rotation, r.start_model)),
            1.0f - 1e-6f);
  EXPECT_GT(std::abs(glm::dot(after[rig.lower].rotation, r.mid_model)),
            1.0f - 1e-6f);
  // The hips and whatever else sits above the leg did not move.
  EXPECT_EQ(after[rig.hips].translation, model[rig.hips].translation);

  // The model-space helper agrees with the FK pass.
  Transform s = model[rig.upper], m = model[rig.lower], e = model[rig.foot];
  apply_two_bone_ik(cs, cm, s, m, e);
  EXPECT_LT(glm::length(m.translation - after[rig.lower].translation), 1e-5f);
  EXPECT_LT(glm::length(e.translation - after[rig.foot].translation), 1e-5f);
  EXPECT_GT(std::abs(glm::dot(s.rotation, after[rig.upper].rotation)),
            1.0f - 1e-6f);
  EXPECT_GT(std::abs(glm::dot(m.rotation, after[rig.lower].rotation)),
            1.0f - 1e-6f);
}

TEST(TwoBoneIkHelpers, FootKeepsDesiredModelRotation) {
  run_helper_case(false);
}

TEST(TwoBoneIkHelpers, ThighTwistJointBetweenStartAndMid) {
  run_helper_case(true);
}

TEST(TwoBoneIkHelpers, LocalRotationForModelIsExactInverse) {
  const Quat parent = glm::normalize(Quat(0.3f, -0.5f, 0.7f, 0.2f));
  const Quat desired = glm::normalize(Quat(-0.1f, 0.4f, 0.2f, 0.9f));
  const Quat local = local_rotation_for_model(parent, desired);
  EXPECT_GT(std::abs(glm::dot(parent * local, desired)), 1.0f - 1e-6f);
}

}  // namespace
}  // namespace gait
