#include "gait/runtime/leg_solver.h"

#include <algorithm>
#include <cmath>

#include "gait/runtime/motion_asset.h"
#include "gait/runtime/two_bone_ik.h"

// GAIT_NO_SIMD builds the scalar code instead (it gives the same answers).
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(GAIT_NO_SIMD)
#include <emmintrin.h>
#define GAIT_LEG_SOLVER_SSE2 1
#endif

namespace gait {
namespace {

// Departing (toe-off) shape; see departing_target(). Fractions are of the
// Departing phase's progress, heights in metres.
// Over the first kDepartEase the foot eases from the Supporting pose into the
// animation's heel rise, so the goal leaves the lock with zero velocity.
constexpr float kDepartEase = 0.25f;
// The planted toe is released as the animation lifts it: the release starts
// when the FK toe is kToeLiftStart above the locked toe and is complete
// kToeLiftSpan higher (a toe joint sits a few cm above the sole, and at the
// lock the toe may not be fully down yet, so "lifted" is taken with margin).
constexpr float kToeLiftStart = 0.01f;
constexpr float kToeLiftSpan = 0.03f;
// solve_leg()'s pole: the animated knee's bend, made up forward to at least
// this share of the bend the goal needs.
constexpr float kMinPoleShare = 0.25f;
// Whatever the toe does, the foot rejoins FK by the end of Departing: the
// release is forced over progress [kDepartForceFrom, 1]. Later means less
// skate (the toe is higher when the planted-to-FK gap is crossed) but a
// faster catch-up of that gap, i.e. larger joint accelerations (pops); 0.7
// keeps the path-following suite's pops at or below those of a release over
// the whole second half of Departing.
constexpr float kDepartForceFrom = 0.7f;

float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

// The swing aims at its landing over this part of Flying (landing_aim()).
constexpr float kAimFrom = 0.5f;
constexpr float kAimTo = 0.9f;

// Departing: the toe stays where it was planted (horizontally) while the
// foot turns about it as the animation raises the heel; the toe follows the
// animation's height. The planted-to-FK offset of the toe is released when
// the animation lifts the toe (or Departing is nearly over), and the foot's
// rotation (heel rise, plus the yaw the body turned since the lock) blends
// into FK over the whole phase, so a turning body pivots the planted foot on
// its toe instead of sliding it. Every weight is a smoothstep with zero
// slope at both ends: the goal is continuous in position and velocity with
// Supporting (p = 0) and with Flying (p = 1, where it is exactly FK).
FootTarget departing_target(float progress, const FootTarget& fk, const Quat& fk_source_rotation,
                            const FootLock& lock, const Vec3& tip_local, bool hold_to_lift) {
  // The foot's own rotation since the lock (the heel rise), replayed on the
  // locked foot, eased in from the Supporting pose.
  const float ease = smoothstep(progress / kDepartEase);
  const Quat rise = glm::conjugate(lock.source_rotation) * fk_source_rotation;
  const Quat pivot_rot = nlerp(lock.rotation, glm::normalize(lock.rotation * rise), ease);
  const Quat rot = nlerp(pivot_rot, fk.rotation, smoothstep(progress));
  const Vec3 locked_toe = lock.position + lock.rotation * tip_local;
  const Vec3 fk_toe = fk.position + fk.rotation * tip_local;
  // The held toe: planted horizontally, at the animation's height.
  const Vec3 held_toe(locked_toe.x, locked_toe.y + (fk_toe.y - locked_toe.y) * ease,
                      locked_toe.z);
  const float lifted =
      ease * smoothstep((fk_toe.y - locked_toe.y - kToeLiftStart) / kToeLiftSpan);
  const float forced = smoothstep((progress - kDepartForceFrom) / (1.0f - kDepartForceFrom));
  // Held to the end: the toe rises where it was planted, and what is left
  // is the caller's to release in the air.
  const float release = hold_to_lift ? 0.0f : 1.0f - (1.0f - lifted) * (1.0f - forced);
  const Vec3 toe = held_toe + (fk_toe - held_toe) * release;
  return {toe - rot * tip_local, rot};
}

}  // namespace

PhaseState phase_state(const MotionAsset& asset, Side s, float u) {
  const Cycle& c = asset.cycle();
  const float n = static_cast<float>(c.frame_count);
  const float w = wrap_frames(u, n);
  const FootTimeline& t = asset.timeline(s);
  PhaseState st;
  // Phase boundaries are whole frames; the phase at u is that of floor(u).
  const int f = std::min(static_cast<int>(w), c.frame_count - 1);
  st.phase = c.phase(s, f);
  st.backward = c.backward;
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
                       const Vec3& tip_local, bool hold_to_lift) {
  if (ph.backward && ph.phase == FootPhase::kLanding) {
    // The toe comes down first: held over the lock's toe while the foot
    // rolls down about it.
    const float w = smoothstep(ph.progress);
    const Quat roll = glm::conjugate(lock.source_rotation) * fk_source_rotation;
    const Quat rot = nlerp(fk.rotation, glm::normalize(lock.rotation * roll), w);
    const Vec3 locked_toe = lock.position + lock.rotation * tip_local;
    const Vec3 fk_toe = fk.position + fk.rotation * tip_local;
    const Vec3 toe(locked_toe.x, fk_toe.y + (locked_toe.y - fk_toe.y) * w, locked_toe.z);
    return {toe - rot * tip_local, rot};
  }
  if (ph.backward && ph.phase == FootPhase::kDeparting) {
    // The heel leaves last: the ankle stays over the lock while the foot
    // turns up into the animation.
    const float w = smoothstep(1.0f - ph.progress);
    return {Vec3(lock.position.x, fk.position.y + (lock.position.y - fk.position.y) * w,
                 lock.position.z),
            nlerp(fk.rotation, lock.rotation, w)};
  }
  switch (ph.phase) {
    case FootPhase::kFlying:
      return fk;
    case FootPhase::kSupporting:
      return {lock.position, lock.rotation};
    case FootPhase::kLanding: {
      const float w = smoothstep(ph.progress);
      return {Vec3(lock.position.x, fk.position.y + (lock.position.y - fk.position.y) * w,
                   lock.position.z),
              nlerp(fk.rotation, lock.rotation, w)};
    }
    case FootPhase::kDeparting:
      return departing_target(ph.progress, fk, fk_source_rotation, lock, tip_local, hold_to_lift);
  }
  return fk;
}

float landing_aim(float progress) {
  return smoothstep((progress - kAimFrom) / (kAimTo - kAimFrom));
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
  if (goal.position == fk.foot.translation && goal.rotation == fk.foot.rotation &&
      is_finite(goal.position)) {
    // The animated leg already reaches the goal (a Flying foot nothing
    // pushed, the pelvis not lowered): the IK would give it back to round-off
    // (soft IK never softens the animation's own reach).
    out->upper_rotation = fk.upper.rotation;
    out->lower_rotation = fk.lower.rotation;
    out->foot_rotation = goal.rotation;
    out->knee = fk.lower.translation;
    out->ankle = fk.foot.translation;
    out->tip = fk.tip;
    out->residual = 0.0f;
    out->reached = true;
    return Status::Ok();
  }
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
  // A knee bends forward: the animation's bend is kept where it bends that
  // way, a hyperextended (backward) part of it is dropped, and what is left
  // is made up forward to 0.2 % of the reach, or to kMinPoleShare of the
  // bend the goal needs if that is more, so that a straight or
  // hyperextended animated knee bends forward instead of toward its noise
  // (and a bent one is as animated). The bend of a nearly straight knee
  // turns fast as the leg swings through straight; a goal far from the
  // animated ankle (a swinging foot carrying its repair) bends the knee
  // far more than the animation does, in that fast-turning plane: 9 cm of
  // repair swung CesiumMan's knee 7 cm sideways in one tick.
  {
    Vec3 f = forward;
    if (axis_len > 1e-6f) f -= axis * (glm::dot(forward, axis) / (axis_len * axis_len));
    const float f_len = glm::length(f);
    if (f_len > 1e-6f) {
      f *= 1.0f / f_len;
      const float back = glm::dot(bend, f);
      if (back < 0.0f) bend -= f * back;
      const float len = glm::length(bend);
      // How far the knee stands off the hip-goal line at the goal.
      const float d = std::min(glm::length(goal.position - hip), reach);
      const float along = d > 1e-6f ? (upper * upper - lower * lower + d * d) / (2.0f * d) : 0.0f;
      const float across = std::sqrt(std::max(0.0f, upper * upper - along * along));
      const float least = std::max(0.002f * reach, kMinPoleShare * across);
      if (len < least) bend += f * (least - len);
    }
  }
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
  for (int s = 0; s < kSideCount; ++s) {
    out->goal[s] = foot_target(in[s].phase, {fk[s].foot.translation, fk[s].foot.rotation},
                               in[s].fk_source_rotation, in[s].lock, in[s].tip_local,
                               in[s].hold_to_lift);
    if (in[s].phase.phase == FootPhase::kFlying)
      out->goal[s].position +=
          in[s].air_offset + landing_aim(in[s].phase.progress) * in[s].landing_offset;
  }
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
  // A toe held to its lift (hold_to_lift), and the offset a lifted foot
  // carries, give way as the leg runs out of reach: the goal slides toward
  // the animated foot just enough to be reached, rather than leave the leg
  // short of it.
  for (int s = 0; s < kSideCount; ++s) {
    const bool held = in[s].hold_to_lift && in[s].phase.phase == FootPhase::kDeparting &&
                      !in[s].phase.backward;
    const bool carried = in[s].phase.phase == FootPhase::kFlying &&
                         (in[s].air_offset != Vec3(0.0f) || in[s].landing_offset != Vec3(0.0f));
    if (!held && !carried) continue;
    const Vec3 hip = fk[s].upper.translation;
    const float reach = soft_reach(fk[s], soft_start);
    // The animated foot where it stands (fk[] is lowered by the drop; the
    // goals are not).
    const Vec3 from = out->goal[s].position,
               animated = fk[s].foot.translation + Vec3(0.0f, drop, 0.0f);
    auto outside = [&](float t) { return glm::length(from + (animated - from) * t - hip) > reach; };
    if (!outside(0.0f)) continue;
    const float t = outside(1.0f) ? 1.0f : give_way([&](float x) { return !outside(x); });
    out->goal[s].position = from + (animated - from) * t;
  }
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
    leg_capsules(fk[s].upper.translation, l.knee, l.ankle, l.tip, radii[s], caps[s]);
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

int leg_to_move(const FootGoalInput in[kSideCount]) {
  // The one in the air (Flying), else one still settling (Landing) against
  // one that is planted; never a planted one.
  auto rank = [&](int s) {
    const FootPhase ph = in[s].phase.phase;
    return ph == FootPhase::kFlying ? 2 : ph == FootPhase::kLanding ? 1 : 0;
  };
  if (rank(0) == 2 && rank(1) == 2)
    return in[0].phase.progress >= in[1].phase.progress ? 0 : 1;
  return rank(0) == rank(1) ? -1 : rank(0) > rank(1) ? 0 : 1;
}

float keep_legs_apart(const LegPose fk[kSideCount], const FootGoalInput in[kSideCount],
                      const float radii[kSideCount][3], float clearance, int iterations,
                      float soft_start, const Vec3& forward, LegRepair* rep) {
  const int swing = leg_to_move(in);
  // Both planted, or both Landing: nothing to push against (report the gap).
  if (swing < 0) return leg_gap(fk, *rep, radii, 0).separation;
  LegGap g = leg_gap(fk, *rep, radii, swing);
  // The side away from the other leg, for when the closest points coincide
  // (or are one above the other): from the other hip to the swinging one.
  Vec3 apart = fk[swing].upper.translation - fk[1 - swing].upper.translation;
  apart.y = 0.0f;
  // Sideways only, toward the swinging leg's own side: the normal between
  // the closest points turns from behind to ahead as a swinging leg passes
  // the planted one, and a push along it threw the foot 22 cm forward in one
  // tick of a sharp turn. Pushed along the hips' line it never flips.
  const float apart_len = glm::length(apart);
  for (int i = 0; i < iterations && g.separation < clearance; ++i) {
    Vec3 n;
    if (apart_len > 1e-6f) {
      n = apart / apart_len;
    } else {
      n = g.on_swing - g.on_other;
      n.y = 0.0f;
      const float len = glm::length(n);
      if (!(len > 1e-4f)) break;
      n /= len;
    }
    // At most 10 cm a pass: legs deeper in each other than that are not a
    // transition to smooth over, and absurd radii from a hostile asset must
    // not throw the foot to infinity.
    // The foot moves the closest point of its leg by about the point's
    // share of the hip-to-ankle length (the leg swings from the hip): a
    // knee or thigh that touches needs the foot pushed further (by at most
    // 4 x the shortfall), or the passes would not converge.
    const Vec3 hip = fk[swing].upper.translation;
    const float reach = glm::length(rep->leg[swing].ankle - hip);
    const float lever =
        reach > 1e-4f ? std::clamp(glm::length(g.on_swing - hip) / reach, 0.25f, 1.0f) : 1.0f;
    FootTarget goal = rep->goal[swing];
    goal.position += n * std::min((clearance - g.separation) / lever, 0.1f);
    LegSolve solved;
    if (!solve_leg(fk[swing], goal, soft_start, forward, &solved).ok()) break;
    rep->goal[swing] = goal;
    rep->leg[swing] = solved;
    g = leg_gap(fk, *rep, radii, swing);
  }
  return g.separation;
}

// Two lower bounds of the distance of two segments settle most pairs: the
// gap of their bounding boxes, and the distance of their lines
// (|(a0 - b0) . n| for n normal to both, when they are not near parallel);
// with a margin far above their rounding (1e-4 m against ~1e-6 m) for legs a
// metre from the origin. A pair they do not settle gets the closest-point
// test keep_legs_apart() itself makes, on the same floats, so the answer is
// the one it would reach.
bool legs_clear(const LegPose fk[kSideCount], const LegRepair& rep,
                const float radii[kSideCount][3], int swing, float clearance) {
  constexpr float kMargin = 1e-4f;  // m
  // Segment i of leg s is points[s][i] -> points[s][i + 1]. (Read in place:
  // copies of the points would be stored and reloaded in pieces.)
  const Vec3* points[kSideCount][4];
  for (int s = 0; s < kSideCount; ++s) {
    points[s][0] = &fk[s].upper.translation;
    points[s][1] = &rep.leg[s].knee;
    points[s][2] = &rep.leg[s].ankle;
    points[s][3] = &rep.leg[s].tip;
  }
  const int other = 1 - swing;
  const Vec3* const* sw = points[swing];
  const Vec3* const* ot = points[other];
  // The pairs their boxes do not settle, one bit per (x, y) at 3 * x + y.
  unsigned open = 0;
#ifdef GAIT_LEG_SOLVER_SSE2
  {
    // One swinging segment against the other leg's three at once (lane y is
    // segment y; lane 3 is unused).
    auto lo = [&](int c) {
      return _mm_setr_ps(std::min((*ot[0])[c], (*ot[1])[c]), std::min((*ot[1])[c], (*ot[2])[c]),
                         std::min((*ot[2])[c], (*ot[3])[c]), 0.0f);
    };
    auto hi = [&](int c) {
      return _mm_setr_ps(std::max((*ot[0])[c], (*ot[1])[c]), std::max((*ot[1])[c], (*ot[2])[c]),
                         std::max((*ot[2])[c], (*ot[3])[c]), 0.0f);
    };
    const __m128 o_lo[3] = {lo(0), lo(1), lo(2)};
    const __m128 o_hi[3] = {hi(0), hi(1), hi(2)};
    const __m128 r_other = _mm_setr_ps(radii[other][0], radii[other][1], radii[other][2], 0.0f);
    const __m128 zero = _mm_setzero_ps();
    for (int x = 0; x < 3; ++x) {
      const Vec3& a0 = *sw[x];
      const Vec3& a1 = *sw[x + 1];
      __m128 g2 = zero;
      for (int c = 0; c < 3; ++c) {
        const __m128 a_lo = _mm_set1_ps(std::min(a0[c], a1[c]));
        const __m128 a_hi = _mm_set1_ps(std::max(a0[c], a1[c]));
        const __m128 g = _mm_max_ps(
            _mm_max_ps(_mm_sub_ps(o_lo[c], a_hi), _mm_sub_ps(a_lo, o_hi[c])), zero);
        g2 = _mm_add_ps(g2, _mm_mul_ps(g, g));
      }
      const __m128 need =
          _mm_add_ps(_mm_set1_ps(clearance + radii[swing][x] + kMargin), r_other);
      const int settled = _mm_movemask_ps(_mm_cmpge_ps(g2, _mm_mul_ps(need, need)));
      open |= static_cast<unsigned>(~settled & 7) << (3 * x);
    }
  }
#else
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) {
      const float need = clearance + radii[swing][x] + kMargin + radii[other][y];
      float g2 = 0.0f;
      for (int c = 0; c < 3; ++c) {
        const float a_lo = std::min((*sw[x])[c], (*sw[x + 1])[c]);
        const float a_hi = std::max((*sw[x])[c], (*sw[x + 1])[c]);
        const float b_lo = std::min((*ot[y])[c], (*ot[y + 1])[c]);
        const float b_hi = std::max((*ot[y])[c], (*ot[y + 1])[c]);
        const float g = std::max(std::max(b_lo - a_hi, a_lo - b_hi), 0.0f);
        g2 += g * g;
      }
      if (!(g2 >= need * need)) open |= 1u << (3 * x + y);
    }
  }
#endif
  for (int pair = 0; pair < 9; ++pair) {
    if (!(open >> pair & 1u)) continue;
    const int x = pair / 3, y = pair % 3;
    const Vec3& a0 = *sw[x];
    const Vec3& a1 = *sw[x + 1];
    const Vec3& b0 = *ot[y];
    const Vec3& b1 = *ot[y + 1];
    const float rx = radii[swing][x], ry = radii[other][y];
    const float need = clearance + rx + kMargin + ry;
    const Vec3 d1 = a1 - a0, d2 = b1 - b0;
    const Vec3 n = glm::cross(d1, d2);
    const float n2 = glm::dot(n, n);
    if (n2 > 1e-4f * glm::dot(d1, d1) * glm::dot(d2, d2)) {  // > ~0.6 degrees from parallel
      const float w = glm::dot(a0 - b0, n);
      if (w * w >= need * need * n2) continue;
    }
    const SegmentClosestPoints cp = closest_points_on_segments(a0, a1, b0, b1);
    if (std::sqrt(cp.distance_squared) - rx - ry < clearance) return false;
  }
  return true;
}

}  // namespace gait
