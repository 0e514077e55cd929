#include "gait/runtime/leg_solver.h"

#include <algorithm>
#include <cmath>

#include "gait/runtime/motion_asset.h"
#include "gait/runtime/two_bone_ik.h"

namespace gait {
namespace {

// Fraction of Departing during which the toe stays locked before the foot
// blends back into the animation.
constexpr float kDepartHold = 0.5f;

float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

// Frames from `from` forward to `to` on a circle of n frames.
float circular_span(float from, float to, float n) {
  float d = std::fmod(to - from, n);
  if (d < 0.0f) d += n;
  return d;
}

}  // namespace

PhaseState phase_state(const MotionAsset& asset, Side s, float u) {
  const Cycle& c = asset.cycle();
  const float n = static_cast<float>(c.frame_count);
  float w = std::fmod(u, n);
  if (w < 0.0f) w += n;
  const FootTimeline& t = asset.timeline(s);
  PhaseState st;
  // Phase boundaries are whole frames; the phase at u is that of floor(u).
  const int f = std::min(static_cast<int>(w), c.frame_count - 1);
  st.phase = c.phase(s, f);
  auto progress = [&](int start, int end) {
    const float len = circular_span(static_cast<float>(start), static_cast<float>(end), n);
    return len > 0.0f ? circular_span(static_cast<float>(start), w, n) / len : 0.0f;
  };
  switch (st.phase) {
    case FootPhase::kLanding:
      st.progress = progress(t.stance_start, t.support_start);
      st.frames_to_support = circular_span(w, static_cast<float>(t.support_start), n);
      break;
    case FootPhase::kSupporting:
      st.progress = progress(t.support_start, t.depart_start);
      break;
    case FootPhase::kDeparting:
      st.progress = progress(t.depart_start, t.flight_start);
      break;
    case FootPhase::kFlying:
      st.progress = progress(t.flight_start, t.stance_start);
      st.frames_to_support = circular_span(w, static_cast<float>(t.support_start), n);
      break;
  }
  st.progress = std::clamp(st.progress, 0.0f, 1.0f);
  return st;
}

FootTarget foot_target(const PhaseState& ph, const FootTarget& fk,
                       const Quat& fk_source_rotation, const FootLock& lock,
                       const Vec3& tip_local) {
  switch (ph.phase) {
    case FootPhase::kFlying:
      return fk;
    case FootPhase::kSupporting:
      return {lock.position, lock.rotation};
    case FootPhase::kLanding: {
      const float w = smoothstep(ph.progress);
      return {fk.position + (lock.position - fk.position) * w,
              nlerp(fk.rotation, lock.rotation, w)};
    }
    case FootPhase::kDeparting: {
      // Heel rise: the rotation the foot made since the lock, about the toe.
      const Quat rise = glm::conjugate(lock.source_rotation) * fk_source_rotation;
      const Quat pivot_rot = glm::normalize(lock.rotation * rise);
      const Vec3 toe = lock.position + lock.rotation * tip_local;
      const Vec3 pivot_pos = toe - pivot_rot * tip_local;
      // Keep the toe down for most of Departing; rejoin FK as it lifts off.
      const float w = smoothstep((ph.progress - kDepartHold) / (1.0f - kDepartHold));
      return {pivot_pos + (fk.position - pivot_pos) * w, nlerp(pivot_rot, fk.rotation, w)};
    }
  }
  return fk;
}

float pelvis_drop_needed(const Vec3& hip, const Vec3& goal, float reach) {
  const Vec3 v = goal - hip;
  const float horiz2 = v.x * v.x + v.z * v.z;
  if (v.x * v.x + v.y * v.y + v.z * v.z <= reach * reach) return 0.0f;
  const float room = reach * reach - horiz2;
  // Out of reach even with the hip right above: come down to the goal's level.
  if (room <= 0.0f) return std::max(0.0f, -v.y);
  return std::max(0.0f, -v.y - std::sqrt(room));
}

float soft_reach(const LegPose& fk, float soft_start) {
  const float upper = glm::length(fk.lower.translation - fk.upper.translation);
  const float lower = glm::length(fk.foot.translation - fk.lower.translation);
  const float own = glm::length(fk.foot.translation - fk.upper.translation);
  return std::min(upper + lower, std::max(soft_start * (upper + lower), own));
}

Status solve_leg(const LegPose& fk, const FootTarget& goal, float soft_start,
                 const Vec3& forward, LegSolve* out) {
  const Vec3 hip = fk.upper.translation;
  const Vec3 knee = fk.lower.translation;
  const Vec3 ankle = fk.foot.translation;
  const float upper = glm::length(knee - hip);
  const float lower = glm::length(ankle - knee);
  const float reach = upper + lower;
  // The knee's bend direction in the animation, as the pole.
  const Vec3 axis = ankle - hip;
  const float axis_len = glm::length(axis);
  Vec3 bend = knee - hip;
  if (axis_len > 1e-6f) bend -= axis * (glm::dot(bend, axis) / (axis_len * axis_len));
  const float bend_len = glm::length(bend);
  const Vec3 bend_dir = bend_len > 1e-3f * reach ? bend / bend_len : forward;
  // Soft IK never softens what the animation itself reaches.
  const float own = reach > 0.0f ? axis_len / reach : 0.0f;
  const float soft = std::clamp(std::max(soft_start, own + 1e-4f), 0.0f, 1.0f);

  Quat start_fix, mid_fix;
  float residual = 0.0f;
  bool reached = true;
  TwoBoneIkJob ik;
  ik.start = fk.upper;
  ik.mid = fk.lower;
  ik.end = fk.foot;
  ik.target = goal.position;
  ik.pole = knee + bend_dir * (0.5f * reach);
  ik.soft_start = soft;
  ik.start_correction = &start_fix;
  ik.mid_correction = &mid_fix;
  ik.residual = &residual;
  ik.reached = &reached;
  GAIT_RETURN_IF_ERROR(ik.run());
  out->upper_rotation = glm::normalize(start_fix * fk.upper.rotation);
  out->lower_rotation = glm::normalize(mid_fix * start_fix * fk.lower.rotation);
  out->foot_rotation = goal.rotation;
  out->knee = hip + start_fix * (knee - hip);
  out->ankle = out->knee + (mid_fix * start_fix) * (ankle - knee);
  // The tip follows the foot's new orientation.
  const Vec3 tip_local = glm::conjugate(fk.foot.rotation) * (fk.tip - ankle);
  out->tip = out->ankle + goal.rotation * tip_local;
  out->residual = residual;
  out->reached = reached;
  return Status::Ok();
}

Status repair_legs(LegPose fk[kSideCount], const FootGoalInput in[kSideCount],
                   float soft_start, float max_drop, const Vec3& forward, LegRepair* out) {
  // Goals come from the animation as it stands on the ground: a drop of the
  // pelvis lowers the body, not where the feet should be.
  for (int s = 0; s < kSideCount; ++s)
    out->goal[s] = foot_target(in[s].phase, {fk[s].foot.translation, fk[s].foot.rotation},
                               in[s].fk_source_rotation, in[s].lock, in[s].tip_local);
  float drop = 0.0f;
  if (max_drop > 0.0f) {
    for (int s = 0; s < kSideCount; ++s)
      drop = std::max(drop, pelvis_drop_needed(fk[s].upper.translation, out->goal[s].position,
                                               soft_reach(fk[s], soft_start)));
    drop = std::min(drop, max_drop);
    for (int s = 0; s < kSideCount; ++s) {
      fk[s].upper.translation.y -= drop;
      fk[s].lower.translation.y -= drop;
      fk[s].foot.translation.y -= drop;
      fk[s].tip.y -= drop;
    }
  }
  out->pelvis_drop = drop;
  for (int s = 0; s < kSideCount; ++s)
    GAIT_RETURN_IF_ERROR(solve_leg(fk[s], out->goal[s], soft_start, forward, &out->leg[s]));
  return Status::Ok();
}

namespace {

// The legs' capsules (thigh, shin, foot) as solved, and the closest pair.
struct LegGap {
  float separation = 1e9f;
  Vec3 on_swing{0.0f};
  Vec3 on_other{0.0f};
};

LegGap leg_gap(const LegPose fk[kSideCount], const LegRepair& rep,
               const float radii[kSideCount][3], int swing) {
  Capsule caps[kSideCount][3];
  for (int s = 0; s < kSideCount; ++s) {
    const LegSolve& l = rep.leg[s];
    caps[s][0] = {fk[s].upper.translation, l.knee, radii[s][0]};
    caps[s][1] = {l.knee, l.ankle, radii[s][1]};
    caps[s][2] = {l.ankle, l.tip, radii[s][2]};
  }
  LegGap g;
  const int other = 1 - swing;
  for (const Capsule& x : caps[swing])
    for (const Capsule& y : caps[other]) {
      const SegmentClosestPoints c = closest_points_on_segments(x.a, x.b, y.a, y.b);
      const float sep = std::sqrt(c.distance_squared) - x.radius - y.radius;
      if (sep < g.separation) g = {sep, c.on_first, c.on_second};
    }
  return g;
}

}  // namespace

float keep_legs_apart(const LegPose fk[kSideCount], const FootGoalInput in[kSideCount],
                      const float radii[kSideCount][3], float clearance, int iterations,
                      float soft_start, const Vec3& forward, LegRepair* rep) {
  // The leg to move: the one in the air (Flying), else one still settling
  // (Landing) against one that is planted; never a planted one.
  auto rank = [&](int s) {
    const FootPhase ph = in[s].phase.phase;
    return ph == FootPhase::kFlying ? 2 : ph == FootPhase::kLanding ? 1 : 0;
  };
  if (rank(0) == rank(1)) {
    // Both planted, or both free: nothing to push against (report the gap).
    return leg_gap(fk, *rep, radii, 0).separation;
  }
  const int swing = rank(0) > rank(1) ? 0 : 1;
  LegGap g = leg_gap(fk, *rep, radii, swing);
  // The side away from the other leg, for when the closest points coincide
  // (or are one above the other): from the other hip to the swinging one.
  Vec3 apart = fk[swing].upper.translation - fk[1 - swing].upper.translation;
  apart.y = 0.0f;
  for (int i = 0; i < iterations && g.separation < clearance; ++i) {
    Vec3 n = g.on_swing - g.on_other;
    n.y = 0.0f;
    const float len = glm::length(n);
    if (len > 1e-4f) {
      n /= len;
    } else {
      const float a = glm::length(apart);
      if (!(a > 1e-6f)) break;
      n = apart / a;
    }
    FootTarget goal = rep->goal[swing];
    goal.position += n * (clearance - g.separation);
    LegSolve solved;
    if (!solve_leg(fk[swing], goal, soft_start, forward, &solved).ok()) break;
    rep->goal[swing] = goal;
    rep->leg[swing] = solved;
    g = leg_gap(fk, *rep, radii, swing);
  }
  return g.separation;
}

}  // namespace gait
