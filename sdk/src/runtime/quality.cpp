#include "gait/runtime/quality.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gait/runtime/capsule.h"
#include "gait/runtime/leg_solver.h"
#include "gait/runtime/motion_asset.h"
#include "quality_terms.h"

namespace gait {

const char* discard_reason_name(DiscardReason reason) {
  switch (reason) {
    case DiscardReason::kNone: return "none";
    case DiscardReason::kIk: return "ik";
    case DiscardReason::kContinuity: return "continuity";
    case DiscardReason::kCollision: return "collision";
  }
  return "unknown";
}

Outcome outcome_of(const Cycle& c, const DeformParams& p) {
  Outcome o;
  o.facing_offset = p.facing;
  if (!(p.cadence > 0.0f) || c.frame_count <= 0) return o;
  PathState path;
  advance_path(c, p, 0.0f, static_cast<float>(c.frame_count), &path);
  const float seconds = cycle_seconds(c, p.cadence);
  const Vec2 v = path.position / seconds;
  // The root's yaw off the way the walk faces: a backward cycle's body
  // faces against the path, yaw pi (reversed()), and its outcome is
  // measured as if it faced along it, as the controller asks for it.
  float mean_yaw = 0.0f;
  for (int i = 0; i < c.frame_count; ++i)
    mean_yaw += c.backward ? wrap_angle(c.root[i].yaw - kPi) : c.root[i].yaw;
  mean_yaw /= c.frame_count;
  const float yaw = 0.5f * p.turn + mean_yaw + p.facing;
  const Vec2 forward = rotate_xz(Vec2(0.0f, 1.0f), yaw);
  const Vec2 left = rotate_xz(Vec2(1.0f, 0.0f), yaw);
  o.speed_along = glm::dot(v, forward);
  o.speed_across = glm::dot(v, left);
  o.turn_rate = p.turn / seconds;
  return o;
}

namespace {

constexpr float kIkNoiseFloor = 1e-4f;  // m

// Segment directions (thigh, shin, foot) of one leg in the root frame.
void segment_dirs(const LegFrame& f, int s, Vec3 out[3]) {
  const Quat inv = glm::conjugate(f.root_rotation);
  const Vec3 pts[4] = {f.hip[s], f.knee[s], f.ankle[s], f.tip[s]};
  for (int k = 0; k < 3; ++k) {
    const Vec3 d = inv * (pts[k + 1] - pts[k]);
    const float len = glm::length(d);
    out[k] = len > 1e-9f ? d / len : Vec3(0.0f, -1.0f, 0.0f);
  }
}

float frame_excess(const MotionAsset& a, const LegFrame& prev, const LegFrame& cur) {
  float worst = -1e9f;
  for (int s = 0; s < kSideCount; ++s) {
    Vec3 d0[3], d1[3];
    segment_dirs(prev, s, d0);
    segment_dirs(cur, s, d1);
    for (int k = 0; k < 3; ++k) {
      const float turn = std::acos(std::clamp(glm::dot(d0[k], d1[k]), -1.0f, 1.0f));
      worst = std::max(worst, turn - a.source_segment_turn(static_cast<Side>(s), k));
    }
  }
  return worst;
}

float min_leg_separation(const MotionAsset& a, const LegFrame& f) {
  Capsule caps[kSideCount][3];
  for (int s = 0; s < kSideCount; ++s) {
    float radii[3];
    a.leg(static_cast<Side>(s)).radii(radii);
    leg_capsules(f.hip[s], f.knee[s], f.ankle[s], f.tip[s], radii, caps[s]);
  }
  float m = 1e9f;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y) m = std::min(m, capsule_separation(caps[0][x], caps[1][y]));
  return m;
}

}  // namespace

float continuity_excess(const MotionAsset& a, const QualityTrace& trace) {
  float worst = -1e9f;
  for (size_t i = 1; i < trace.frames.size(); ++i)
    worst = std::max(worst, frame_excess(a, trace.frames[i - 1], trace.frames[i]));
  return worst;
}

QualitySample evaluate_quality(const MotionAsset& a, const DeformParams& p, QualityTrace* trace) {
  const Cycle& c = a.cycle();
  const QualitySettings& set = a.settings();
  const int n = c.frame_count;
  QualitySample q;
  q.params = p;
  q.outcome = outcome_of(c, p);
  if (!p.is_finite() || p.stride < 0.0f || !(p.cadence > 0.0f)) {
    q.reason = DiscardReason::kIk;
    q.ik_error = 1e9f;
    grade_failed(&q);
    return q;
  }
  // Frames 0..4N-1 of the simulation are cycle frames -N..3N-1: the cycle
  // before (for locks of feet planted at the start), the two measured
  // cycles, and one after (for locks predicted during Landing).
  thread_local std::vector<Transform> roots;
  thread_local std::vector<LegFrame> measured;  // the 2N measured frames, for the terms
  measured.clear();
  roots.resize(static_cast<size_t>(4 * n));
  PathState path;
  for (int k = 0; k < 4 * n; ++k) {
    roots[k] = root_transform(c, p, path, static_cast<float>(k % n));
    advance_path(c, p, static_cast<float>(k), static_cast<float>(k + 1), &path);
  }
  auto lock_at = [&](int k, const LegJoints& l) {
    const Transform& m = a.model(k % n)[l.foot];
    return FootLock{transform_point(roots[k], m.translation), roots[k].rotation * m.rotation,
                    m.rotation};
  };

  float ik_error = 0.0f, drift = 0.0f, excess = -1e9f, min_sep = 1e9f;
  const float max_drop = set.max_pelvis_drop * (a.leg(Side::kLeft).upper_length +
                                                a.leg(Side::kLeft).lower_length);
  LegFrame prev{}, cur{};
  for (int k = n - 1; k < 3 * n; ++k) {
    const Transform& root = roots[k];
    const auto model = a.model(k % n);
    cur.root_rotation = root.rotation;
    const Vec3 forward = root.rotation * Vec3(0.0f, 0.0f, 1.0f);
    // Legs as animated, the lock and goal of each foot.
    LegPose fk[kSideCount];
    FootGoalInput in[kSideCount];
    for (int s = 0; s < kSideCount; ++s) {
      const Side side = static_cast<Side>(s);
      const LegJoints& l = c.legs.legs[s];
      const LegGeometry& g = a.leg(side);
      fk[s].upper = root * model[l.upper];
      fk[s].lower = root * model[l.lower];
      fk[s].foot = root * model[l.foot];
      fk[s].tip = g.tip != kNoJoint ? transform_point(root, model[g.tip].translation)
                                    : fk[s].foot.translation;
      in[s].phase = phase_state(a, side, static_cast<float>(k));
      // The lock: the FK foot where this stance's Supporting starts.
      int ks = k;
      if (in[s].phase.phase == FootPhase::kLanding) {
        ks = k + static_cast<int>(std::lround(in[s].phase.frames_to_support));
      } else if (in[s].phase.phase != FootPhase::kFlying) {
        const int t = a.timeline(side).support_start;
        ks = k - (((k - t) % n) + n) % n;
      }
      in[s].lock = lock_at(ks, l);
      if (in[s].phase.phase == FootPhase::kFlying) {
        // The swing aims at where its Landing holds the ankle: over the next
        // lock, against the FK ankle when Landing starts (as the controller).
        const FootTimeline& t = a.timeline(side);
        const int landing = ((t.support_start - t.stance_start) % n + n) % n;
        const int next = k + static_cast<int>(std::lround(in[s].phase.frames_to_support));
        // (Backward, the toe comes down first: it is the toe that is aimed.)
        const int aimed = c.backward && g.tip != kNoJoint ? g.tip : l.foot;
        const Vec3 lock = transform_point(roots[next], a.model(next % n)[aimed].translation);
        const Vec3 down = transform_point(roots[next - landing],
                                          a.model((next - landing) % n)[aimed].translation);
        in[s].landing_offset = Vec3(lock.x - down.x, 0.0f, lock.z - down.z);
      }
      const Transform& src_foot = model[l.foot];
      in[s].fk_source_rotation = src_foot.rotation;
      in[s].tip_local = g.tip != kNoJoint ? glm::conjugate(src_foot.rotation) *
                                                (model[g.tip].translation - src_foot.translation)
                                          : Vec3(0.0f);
    }
    LegRepair rep;
    if (!repair_legs(fk, in, set.soft_ik_start, max_drop, forward, &rep).ok()) {
      q.reason = DiscardReason::kIk;
      q.ik_error = 1e9f;
      grade_failed(&q);
      return q;
    }
    for (int s = 0; s < kSideCount; ++s) {
      const LegSolve& sol = rep.leg[s];
      cur.hip[s] = fk[s].upper.translation;
      cur.knee[s] = sol.knee;
      cur.ankle[s] = sol.ankle;
      cur.tip[s] = sol.tip;
      cur.lock[s] = in[s].lock.position;
      cur.goal[s] = rep.goal[s].position;
      cur.phase[s] = in[s].phase.phase;
      cur.residual[s] = sol.residual;
      if (k >= n) {
        // Below kIkNoiseFloor a residual is the float round-off of the solve.
        if (sol.residual > kIkNoiseFloor) ik_error += sol.residual;
        if (in[s].phase.phase == FootPhase::kSupporting)
          drift = std::max(drift, glm::length(sol.ankle - in[s].lock.position));
      }
    }
    cur.pelvis_drop = rep.pelvis_drop;
    if (k >= n) {
      excess = std::max(excess, frame_excess(a, prev, cur));
      min_sep = std::min(min_sep, min_leg_separation(a, cur));
      measured.push_back(cur);
      if (trace) trace->frames.push_back(cur);
    }
    prev = cur;
  }
  q.ik_error = ik_error;
  q.planted_drift = drift;
  q.joint_jump = excess;
  q.min_separation = min_sep;
  if (ik_error > set.max_ik_error || drift > set.max_planted_drift)
    q.reason = DiscardReason::kIk;
  else if (min_sep < -set.collision_tolerance)
    q.reason = DiscardReason::kCollision;
  else if (excess > set.max_joint_jump)
    q.reason = DiscardReason::kContinuity;
  grade_sample(a.quality_reference(), set, measure_frames(a, measured, p.cadence), &q);
  return q;
}

}  // namespace gait
