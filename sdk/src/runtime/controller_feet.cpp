// The controller's feet: the locks and swing plans each foot carries from
// tick to tick, the stand, and the pose (sampling, foot repair, IK).
#include <algorithm>
#include <cmath>

#include "gait/runtime/controller.h"

namespace gait {
namespace {

float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

Vec3 on_ground(Vec3 p) { return {p.x, 0.0f, p.z}; }

// A world-space goal input into root space (what the pose lives in).
void into_root(const Transform& inv_root, FootGoalInput* in) {
  const Quat r = inv_root.rotation;
  in->lock.position = transform_point(inv_root, in->lock.position);
  in->lock.rotation = glm::normalize(r * in->lock.rotation);
  SwingPlan& p = in->swing;
  p.from = r * p.from;
  p.from_rate = r * p.from_rate;
  p.to = r * p.to;
  p.to_rate = r * p.to_rate;
  in->landing_offset = r * in->landing_offset;
  p.from_rotation = glm::normalize(r * p.from_rotation * glm::conjugate(r));
}

FootTarget to_world(const Transform& root, const FootTarget& t) {
  return {transform_point(root, t.position), glm::normalize(root.rotation * t.rotation)};
}

FootTarget to_root(const Transform& inv_root, const FootTarget& t) {
  return {transform_point(inv_root, t.position), glm::normalize(inv_root.rotation * t.rotation)};
}

}  // namespace

const char* foot_contact_name(FootContact c) {
  switch (c) {
    case FootContact::kNone: return "none";
    case FootContact::kHeel: return "heel";
    case FootContact::kWholeFoot: return "foot";
    case FootContact::kToe: return "toe";
  }
  return "unknown";
}

void Controller::update_phases() {
  phases_u_ = u_;  // compute_pose() reuses the phases while u_ stays
  for (int s = 0; s < kSideCount; ++s) phases_[s] = phase_state(*asset_, static_cast<Side>(s), u_);
}

void Controller::step_feet(const PathState& before, float u_before, float du) {
  update_phases();
  if (settings_.mode != ControllerMode::kGait || !(du > 0.0f)) return;
  const float n = static_cast<float>(asset_->cycle().frame_count);
  for (int s = 0; s < kSideCount; ++s) {
    const FootTimeline& t = asset_->timeline(static_cast<Side>(s));
    // Where in this step the foot left the ground and where its swing
    // plan ended (frames after u_before); a plan opened in this step may
    // end in it too.
    auto at = [&](float a) {
      PathState p = before;
      advance_path(asset_->cycle(), params_, u_before, u_before + a, &p);
      return p;
    };
    const float open = circular_span(u_before, static_cast<float>(t.flight_start), n);
    const bool opened = open > 0.0f && open <= du;
    if (opened) open_swing(s, at(open), u_before + open);
    float close = circular_span(
        u_before, fmod_frames(static_cast<float>(t.flight_start) + memory_[s].swing.end, n), n);
    if (opened && close < open) close += n;  // the end of the plan just opened
    if (close > 0.0f && close <= du) close_swing(s, at(close), u_before + close);
  }
}

void Controller::open_swing(int s, const PathState& at, float u) {
  FootMemory& m = memory_[s];
  const Side side = static_cast<Side>(s);
  m.swing = {};
  m.swing.end = circular_span(static_cast<float>(asset_->timeline(side).flight_start),
                              asset_->timeline(side).swing_end,
                              static_cast<float>(asset_->cycle().frame_count));
  if (!m.pinned) return;  // nothing held: the swing starts from the animation
  swing_from_held_toe(m.lock, tip_in_foot(*asset_, side, asset_->timeline(side).flight_start),
                      fk_foot_at(*asset_, side, params_, at, u), &m.swing);
}

void Controller::predict_landing(int s, const PathState& at, float u, FootLock* lock,
                                 Vec3* offset) const {
  // Where the foot will plant (plant_lock()), the parameters held (and where
  // keep_legs_apart() pushed it); and the offset that brings the ankle there
  // when Landing starts.
  const Side side = static_cast<Side>(s);
  const FootTimeline& t = asset_->timeline(side);
  const float n = static_cast<float>(asset_->cycle().frame_count);
  const float to_landing = circular_span(u, static_cast<float>(t.stance_start), n);
  const float to_support = circular_span(u, static_cast<float>(t.support_start), n);
  const FkFoot landing = fk_foot_ahead(*asset_, side, params_, at, u, u + to_landing);
  *lock = plant_lock(landing, fk_foot_ahead(*asset_, side, params_, at, u, u + to_support));
  lock->position += Vec3(push_[s].x, 0.0f, push_[s].z);
  *offset = landing_offset(*lock, landing);
}

void Controller::close_swing(int s, const PathState& at, float u) {
  FootMemory& m = memory_[s];
  predict_landing(s, at, u, &m.lock, &m.landing_offset);
  m.pinned = true;
}

FootGoalInput Controller::goal_input(int s, const Transform& fk_foot, const Vec3& tip_local) const {
  const Side side = static_cast<Side>(s);
  const FootMemory& m = memory_[s];
  FootGoalInput in;
  in.phase = phases_u_ == u_ ? phases_[s] : phase_state(*asset_, side, u_);
  in.lock = m.lock;
  in.pinned = m.pinned;
  in.landing_offset = m.landing_offset;
  in.fk_source_rotation = fk_foot.rotation;
  in.tip_local = tip_local;
  in.ankle_clearance = fk_foot.translation.y - asset_->stand(side).lowest_ankle;
  if (in.phase.phase == FootPhase::kFlying && in_swing(m.swing, in.phase.frames_into_swing)) {
    // From where the swing started to the landing, predicted from now with
    // the parameters held.
    in.swing = m.swing;
    FootLock next;
    predict_landing(s, path_, u_, &next, &in.swing.to);
    in.swing.to_rate = Vec3(0.0f);
  }
  return in;
}

void Controller::begin_settle() {
  // The stop's end: the foot that passes here (stand_at_ is its passing
  // frame) comes down beside the other, which stays where it is.
  const float n = static_cast<float>(asset_->cycle().frame_count);
  const float d[kSideCount] = {
      circular_span(asset_->timeline(Side::kLeft).passing, u_, n),
      circular_span(asset_->timeline(Side::kRight).passing, u_, n)};
  if (settle_foot_ < 0) settle_foot_ = std::min(d[0], n - d[0]) <= std::min(d[1], n - d[1]) ? 0 : 1;
  const int b = settle_foot_, a = 1 - b;
  update_phases();
  root_ = ::gait::root_transform(asset_->cycle(), params_, path_, u_);
  const Transform inv_root = inverse(root_);
  // Each foot's goal now, in root space.
  FootTarget now[kSideCount];
  for (int s = 0; s < kSideCount; ++s) {
    const Side side = static_cast<Side>(s);
    const FkFoot fk = fk_foot_at(*asset_, side, params_, path_, u_);
    FootTarget goal{fk.ankle, fk.rotation};
    if (settings_.mode == ControllerMode::kGait) {
      FootGoalInput in = goal_input(s, Transform{Vec3(0.0f), fk.source_rotation, Vec3(1.0f)},
                                    tip_in_foot(*asset_, side, static_cast<int>(u_)));
      goal = foot_target(in, goal);
    }
    now[s] = to_root(inv_root, goal);
  }
  settle_from_ = now[b];
  stand_[a] = now[a];
  // Beside the planted foot: as far to the side and as high as in its own
  // stance, level with the other foot, facing as in its stance.
  // Never closer to the other ankle than the shins' and feet's capsules and
  // the clearance allow.
  const FootStand& st = asset_->stand(static_cast<Side>(b));
  const LegGeometry& ga = asset_->leg(static_cast<Side>(a));
  const LegGeometry& gb = asset_->leg(static_cast<Side>(b));
  const float least = std::max(ga.shin_radius + gb.shin_radius, ga.foot_radius + gb.foot_radius) +
                      settings_.leg_clearance;
  const float side = st.ankle.x >= now[a].position.x ? 1.0f : -1.0f;
  const float x = now[a].position.x + side * std::max(std::abs(st.ankle.x - now[a].position.x), least);
  stand_[b] = {Vec3(x, st.ankle.y, now[a].position.z), st.rotation};
  settled_ = 0.0f;
  memory_[a].pinned = true;
  memory_[a].lock = {transform_point(root_, stand_[a].position),
                     glm::normalize(root_.rotation * stand_[a].rotation),
                     memory_[a].lock.source_rotation};
}

FootTarget Controller::stand_goal(int s) const {
  FootTarget t = stand_[s];
  if (s == settle_foot_ && settled_ < 1.0f) {
    const float w = smoothstep(settled_);
    t.position = settle_from_.position + (stand_[s].position - settle_from_.position) * w;
    t.rotation = nlerp(settle_from_.rotation, stand_[s].rotation, w);
  }
  return to_world(root_, t);
}

void Controller::restart_from_stand() {
  // The foot that came down steps off: its swing goes on from where it
  // stands to where it will plant. The other foot stays planted.
  const int b = settle_foot_;
  const Side side = static_cast<Side>(b);
  root_ = ::gait::root_transform(asset_->cycle(), params_, path_, u_);
  const FootTarget goal = stand_goal(b);
  const FkFoot fk = fk_foot_at(*asset_, side, params_, path_, u_);
  const PhaseState ph = phase_state(*asset_, side, u_);
  FootMemory& m = memory_[b];
  m.swing = {};
  if (ph.phase == FootPhase::kFlying) {
    // On from where it stands (not moving) to its landing: by the end of
    // the swing, or by Landing when the stand is later in the swing than that.
    m.swing.start = ph.frames_into_swing;
    m.swing.end = ph.frames_into_swing < ph.swing_frames - 1.0f ? ph.swing_frames
                                                                : ph.flying_frames;
    m.swing.from = goal.position - fk.ankle;
    m.swing.from_rotation = glm::normalize(goal.rotation * glm::conjugate(fk.rotation));
    predict_landing(b, path_, u_, &m.lock, &m.landing_offset);
    m.pinned = true;
  } else {
    // Not in the air in its animation: it plants where it stands.
    m.lock = {goal.position, goal.rotation, fk.source_rotation};
    m.landing_offset = Vec3(0.0f);
    m.pinned = true;
  }
  for (int s = 0; s < kSideCount; ++s) {
    const FootTarget g = stand_goal(s);
    if (s != b) memory_[s].lock = {g.position, g.rotation, memory_[s].lock.source_rotation};
  }
  settle_foot_ = -1;
  settled_ = 0.0f;
}

void Controller::compute_pose() {
  const Cycle& c = asset_->cycle();
  const int j = c.joint_count();
  // The sampler's scratch: on the stack (hot in cache for every controller a
  // thread ticks) unless the skeleton is large.
  alignas(16) float stack_scratch[16 * kStackJoints];
  const std::span<float> scratch =
      j <= kStackJoints ? std::span<float>(stack_scratch, pose_scratch_floats(j))
                        : std::span<float>(fk_scratch_);
  PoseSamplingJob sample;
  sample.asset = asset_;
  sample.layout = layout_.get();
  sample.frame = u_;
  sample.local = local_;
  sample.model = model_;
  sample.scratch = scratch;
  if (!sample.run().ok()) return;  // u_ stays in [0, N): cannot fail
  root_ = ::gait::root_transform(c, params_, path_, u_);
  const Transform inv_root = inverse(root_);
  const bool standing = settle_foot_ >= 0;

  LegPose fk[kSideCount];
  FootGoalInput in[kSideCount];
  for (int s = 0; s < kSideCount; ++s) {
    const Side side = static_cast<Side>(s);
    const LegJoints& l = c.legs.legs[s];
    const LegGeometry& g = asset_->leg(side);
    fk[s].upper = model_[l.upper];
    fk[s].lower = model_[l.lower];
    fk[s].foot = model_[l.foot];
    fk[s].tip = g.tip != kNoJoint ? model_[g.tip].translation : model_[l.foot].translation;
    const Vec3 tip_local = g.tip != kNoJoint
                               ? glm::conjugate(model_[l.foot].rotation) *
                                     (model_[g.tip].translation - model_[l.foot].translation)
                               : Vec3(0.0f);
    if (standing) {
      // At the stand: each foot held at its stand goal.
      const FootTarget goal = stand_goal(s);
      in[s].phase.phase = FootPhase::kSupporting;
      in[s].lock = {goal.position, goal.rotation, model_[l.foot].rotation};
      in[s].fk_source_rotation = model_[l.foot].rotation;
      in[s].tip_local = tip_local;
    } else {
      in[s] = goal_input(s, model_[l.foot], tip_local);
    }
    into_root(inv_root, &in[s]);
  }
  if (settings_.mode != ControllerMode::kGait) {
    // Baselines: the feet are whatever the (deformed) animation does.
    for (int s = 0; s < kSideCount; ++s) {
      const LegJoints& l = c.legs.legs[s];
      FootState& fs = feet_[s];
      fs = {};
      fs.phase = in[s].phase.phase;
      fs.ankle_position = transform_point(root_, model_[l.foot].translation);
    }
    return;
  }
  const QualitySettings& set = asset_->settings();
  const float max_drop = set.max_pelvis_drop * (asset_->leg(Side::kLeft).upper_length +
                                                asset_->leg(Side::kLeft).lower_length);
  LegRepair rep;
  if (!repair_legs(fk, in, set.soft_ik_start, max_drop, Vec3(0.0f, 0.0f, 1.0f), &rep).ok()) {
    // Degenerate legs: keep the animated pose rather than emit garbage.
    rep = {};
    for (int s = 0; s < kSideCount; ++s) {
      const LegJoints& l = c.legs.legs[s];
      rep.leg[s].upper_rotation = model_[l.upper].rotation;
      rep.leg[s].lower_rotation = model_[l.lower].rotation;
      rep.leg[s].foot_rotation = model_[l.foot].rotation;
    }
  }
  // keep_legs_apart() moves only the leg leg_to_move() names; with both
  // feet alike (double support, standing) it only measures, and when no
  // pair of capsules is closer than the clearance it changes nothing either:
  // skip it then (legs_clear() gives the same answer).
  int swing = leg_to_move(in);
  float clearance = settings_.leg_clearance;
  if (swing < 0 && !standing) {
    // Both in contact: a foot on its toe that a turn brought against one
    // planted flat gives way, but only out of the other leg (clearance 0).
    const FootPhase a = in[0].phase.phase, b = in[1].phase.phase;
    if (a == FootPhase::kDeparting && b == FootPhase::kSupporting) swing = 0;
    if (b == FootPhase::kDeparting && a == FootPhase::kSupporting) swing = 1;
    clearance = 0.0f;
  }
  float radii[kSideCount][3];
  for (int s = 0; s < kSideCount; ++s) asset_->leg(static_cast<Side>(s)).radii(radii[s]);
  const FootTarget unpushed[kSideCount] = {rep.goal[0], rep.goal[1]};
  Vec3 wanted[kSideCount] = {Vec3(0.0f), Vec3(0.0f)};
  if (!(swing < 0 || legs_clear(fk, rep, radii, swing, clearance))) {
    // Keep the swinging leg clear of the planted one through parameter
    // changes (fk[] holds the legs as lowered by the pelvis drop).
    keep_leg_apart(fk, swing, radii, clearance, 3, set.soft_ik_start, Vec3(0.0f, 0.0f, 1.0f),
                   &rep);
    for (int s = 0; s < kSideCount; ++s)
      wanted[s] = root_.rotation * (rep.goal[s].position - unpushed[s].position);
  }
  // The push changes at most kPushSpeed: a gap that closes at once (a turn
  // that brings a foot lifting off against the other leg) opens over a few
  // ticks instead of in one jump. A swinging foot plants where it was pushed
  // to (close_swing()).
  const float max_step = kPushSpeed * tick_seconds_;
  for (int s = 0; s < kSideCount; ++s) {
    // A foot on the ground that was pushed stays where it was pushed to: its
    // lock takes the push over (each tick's, so the push starts from zero
    // again). A foot in the air carries its push to where it plants.
    const bool fold = in[s].phase.phase != FootPhase::kFlying && !standing && memory_[s].pinned;
    const Vec3 change = wanted[s] - push_[s];
    const float len = glm::length(change);
    const Vec3 applied = len > max_step ? push_[s] + change * (max_step / len) : wanted[s];
    if (applied != wanted[s]) {
      FootTarget goal = unpushed[s];
      goal.position += inv_root.rotation * applied;
      LegSolve solved;
      if (solve_leg(fk[s], goal, set.soft_ik_start, Vec3(0.0f, 0.0f, 1.0f), &solved).ok()) {
        rep.goal[s] = goal;
        rep.leg[s] = solved;
      }
    }
    if (fold) {
      memory_[s].lock.position += Vec3(applied.x, 0.0f, applied.z);
      push_[s] = Vec3(0.0f);
    } else {
      push_[s] = applied;
    }
  }
  // Lower the body by the pelvis drop and write the solved legs.
  LegWriteJob write;
  write.asset = asset_;
  write.layout = layout_.get();
  write.legs = rep.leg;
  write.pelvis_drop = rep.pelvis_drop > 0.0f ? rep.pelvis_drop : 0.0f;
  write.local = local_;
  write.model = model_;
  write.scratch = scratch;
  if (!write.run().ok()) return;  // the spans and layout are the sampler's: cannot fail
  for (int s = 0; s < kSideCount; ++s) {
    const LegJoints& l = c.legs.legs[s];
    const PhaseState& ph = in[s].phase;
    FootState& fs = feet_[s];
    fs.phase = ph.phase;
    fs.ankle_position = transform_point(root_, model_[l.foot].translation);
    fs.ik_residual = rep.leg[s].residual;
    // Which part holds the foot, and how much it bears.
    FootContact part = FootContact::kNone;
    float contact = 0.0f;
    if (standing) {
      const bool down = s != settle_foot_ || settled_ >= 1.0f;
      part = down ? FootContact::kWholeFoot : FootContact::kNone;
      contact = down ? 1.0f : smoothstep(settled_);
      fs.phase = down ? FootPhase::kSupporting : FootPhase::kLanding;
    } else {
      switch (ph.phase) {
        case FootPhase::kLanding:
          part = FootContact::kHeel;
          contact = smoothstep(ph.progress);
          break;
        case FootPhase::kSupporting:
          part = FootContact::kWholeFoot;
          contact = 1.0f;
          break;
        case FootPhase::kDeparting:
          part = FootContact::kToe;
          contact = 1.0f;
          break;
        case FootPhase::kFlying:
          break;
      }
      if (!memory_[s].pinned) part = FootContact::kNone;
    }
    fs.contact = contact;
    fs.contact_part = part;
    fs.locked = part != FootContact::kNone;
    // The contact point, on the ground under the part that holds the foot.
    const Vec3 ankle = transform_point(root_, rep.leg[s].ankle);
    const Vec3 toe = transform_point(root_, rep.leg[s].tip);
    fs.lock_position = part == FootContact::kToe         ? on_ground(toe)
                       : part == FootContact::kWholeFoot ? on_ground(0.5f * (ankle + toe))
                       : part == FootContact::kHeel      ? on_ground(ankle)
                                                         : Vec3(0.0f);
  }
}

}  // namespace gait
