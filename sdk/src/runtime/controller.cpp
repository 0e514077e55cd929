#include "gait/runtime/controller.h"

#include <algorithm>
#include <cmath>

#include "gait/core/fk.h"

namespace gait {
namespace {

float circular_span(float from, float to, float n) {
  float d = std::fmod(to - from, n);
  if (d < 0.0f) d += n;
  return d;
}

float approach(float value, float target, float alpha, float max_step) {
  const float step = std::clamp((target - value) * alpha, -max_step, max_step);
  return value + step;
}

bool finite2(const Vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

}  // namespace

Result<std::unique_ptr<Controller>> Controller::create(std::shared_ptr<const ParamIndex> index,
                                                       const ControllerSettings& s) {
  if (!index) return Status{StatusCode::kInvalidArgument, "controller: the ParamIndex is null"};
  const float pos[] = {s.turn_gain, s.max_turn_rate, s.smoothing_time, s.stride_rate,
                       s.turn_rate, s.facing_rate, s.cadence_rate, s.max_substep,
                       s.max_tick, s.requery_interval};
  for (float v : pos)
    if (!(v > 0.0f) || !std::isfinite(v))
      return Status{StatusCode::kInvalidArgument,
                    "controller settings: rates, times and gains must be positive and finite"};
  if (!(s.max_speed >= 0.0f) || !std::isfinite(s.max_speed) || !(s.stand_speed >= 0.0f) ||
      !std::isfinite(s.stand_speed))
    return Status{StatusCode::kInvalidArgument,
                  "controller settings: max_speed and stand_speed must be >= 0"};
  if (!(s.leg_clearance >= 0.0f && s.leg_clearance <= 0.1f))
    return Status{StatusCode::kInvalidArgument, "controller settings: leg_clearance must be 0..0.1 m"};
  if (!(s.max_substep >= 1e-3f && s.max_substep <= 1.0f && s.max_tick <= 10.0f))  // bounded work
    return Status{StatusCode::kInvalidArgument,  // per tick (fuzz finding, regression_test.cpp)
                  "controller settings: max_substep must be 0.001..1 s and max_tick <= 10 s"};
  std::unique_ptr<Controller> c(new Controller());
  c->index_ = std::move(index);
  c->asset_ = &c->index_->asset();
  c->settings_ = s;
  const Cycle& cy = c->asset_->cycle();
  c->v0_ = cy.cycle_length() / cy.duration();
  // Where to stand: the middle of each double-support interval (both feet
  // down); a clip without double support stands where a foot lands.
  const int n = cy.frame_count;
  int found = 0;
  for (int f = 0; f < n && found < 2; ++f) {
    auto both = [&](int i) {
      i = (i % n + n) % n;
      return cy.phase(Side::kLeft, i) != FootPhase::kFlying &&
             cy.phase(Side::kRight, i) != FootPhase::kFlying;
    };
    if (!both(f) || both(f - 1)) continue;
    int len = 0;
    while (len < n && both(f + len)) ++len;
    c->stand_frames_[found++] = std::fmod(f + 0.5f * (len - 1), static_cast<float>(n));
  }
  if (found == 0) {
    c->stand_frames_[0] = static_cast<float>(c->asset_->timeline(Side::kLeft).support_start);
    c->stand_frames_[1] = static_cast<float>(c->asset_->timeline(Side::kRight).support_start);
  } else if (found == 1) {
    c->stand_frames_[1] = c->stand_frames_[0];
  }
  c->local_.resize(cy.joint_count());
  c->model_.resize(cy.joint_count());
  c->reset();
  return c;
}

void Controller::reset() {
  u_ = stand_frames_[0];
  stand_at_ = u_;
  path_ = {};
  params_ = {0.0f, 0.0f, 0.0f, 1.0f};
  target_ = params_;
  quality_ = 1.0f;
  state_ = LocomotionState::kStanding;
  for (bool& l : locked_) l = false;
  since_query_ = 1e9f;
  for (Vec3& p : push_) p = Vec3(0.0f);
  update_locks();
  compute_pose();
}

Status Controller::teleport(Vec2 position, float heading) {
  if (!finite2(position) || !std::isfinite(heading))
    return {StatusCode::kInvalidArgument, "teleport: position and heading must be finite"};
  path_.position = position;
  // The world facing is path heading + theta(u) + facing offset.
  path_.heading = wrap_angle(heading - params_.facing - sample_root(asset_->cycle(), u_).yaw);
  for (bool& l : locked_) l = false;
  for (Vec3& p : push_) p = Vec3(0.0f);
  update_locks();
  compute_pose();
  return Status::Ok();
}

float Controller::speed() const {
  return params_.stride * params_.cadence * v0_ * (state_ == LocomotionState::kStanding ? 0.0f : 1.0f);
}

float Controller::stopping_distance() const {
  const Cycle& c = asset_->cycle();
  const float n = static_cast<float>(c.frame_count);
  const float to_stand = std::min(circular_span(u_, stand_frames_[0], n),
                                  circular_span(u_, stand_frames_[1], n));
  return speed() * to_stand / (c.fps * std::max(params_.cadence, 1e-3f));
}

float Controller::next_stand_frame(float u) const {
  const float n = static_cast<float>(asset_->cycle().frame_count);
  const float a = circular_span(u, stand_frames_[0], n);
  const float b = circular_span(u, stand_frames_[1], n);
  return a <= b ? stand_frames_[0] : stand_frames_[1];
}

FootLock Controller::fk_lock_at(Side s, const PathState& path, const DeformParams& p,
                                float u) const {
  const Cycle& c = asset_->cycle();
  const int n = c.frame_count;
  float w = std::fmod(u, static_cast<float>(n));
  if (w < 0.0f) w += n;
  const int i0 = std::min(static_cast<int>(w), n - 1);
  const int i1 = (i0 + 1) % n;
  const int foot = c.legs.leg(s).foot;
  const Transform m = lerp(asset_->model(i0)[foot], asset_->model(i1)[foot], w - i0);
  const Transform root = ::gait::root_transform(c, p, path, u);
  return {transform_point(root, m.translation), glm::normalize(root.rotation * m.rotation),
          m.rotation};
}

void Controller::update_target(Vec2 velocity, float heading) {
  float speed = glm::length(velocity);
  if (settings_.max_speed > 0.0f) speed = std::min(speed, settings_.max_speed);
  float turn_rate = 0.0f, facing = params_.facing;
  if (state_ == LocomotionState::kWalking) {
    const float travel = std::atan2(velocity.x, velocity.y);
    facing = wrap_angle(heading - travel);
    const float err = wrap_angle(travel - path_.heading);
    turn_rate = std::clamp(settings_.turn_gain * err, -settings_.max_turn_rate,
                           settings_.max_turn_rate);
  } else {
    // Stopping: finish the step with the parameters it has.
    target_ = params_;
    return;
  }
  const bool moved = std::abs(speed - last_speed_) > 0.02f ||
                     std::abs(turn_rate - last_query_.turn_rate) > 0.02f ||
                     std::abs(wrap_angle(facing - last_query_.facing_offset)) > 0.02f;
  if (!moved && since_query_ < settings_.requery_interval) return;
  since_query_ = 0.0f;
  last_speed_ = speed;
  last_query_.turn_rate = turn_rate;
  last_query_.facing_offset = facing;
  // Velocity before facing: where the quality space has no valid
  // deformation that walks at the desired speed and turn rate with the
  // desired facing offset (walking sideways, say), the character faces
  // closer to its travel. The offset is tried as asked and halved up to
  // kFacingRetries times; the candidate that best gives the speed and turn
  // rate wins, the facing error counting a quarter as much.
  const ParamIndexOptions& units = index_->options();
  Solved best;
  float best_err = 0.0f;
  for (int tries = 0; tries < kFacingRetries; ++tries) {
    const float f = facing * std::ldexp(1.0f, -tries);
    Solved c;
    if (!solve_target(speed, turn_rate, f, &c)) break;  // no sample
    const float es = (c.speed - speed) / units.speed_unit;
    const float et = (c.turn_rate - turn_rate) / units.turn_rate_unit;
    const float ef = wrap_angle(c.params.facing - facing) / (4.0f * units.facing_unit);
    const float err = es * es + et * et + ef * ef;
    if (tries == 0 || err < best_err) {
      best = c;
      best_err = err;
    }
    if (std::abs(f) < 0.05f || err < 0.04f) break;  // facing ~0, or within 0.2 units
  }
  if (best.quality < 0.0f) return;  // no sample: keep the current target
  target_ = best.params;
  quality_ = best.quality;
}

bool Controller::solve_target(float speed, float turn_rate, float facing, Solved* out) const {
  Outcome want;
  want.speed_along = speed * std::cos(facing);
  want.speed_across = -speed * std::sin(facing);
  want.turn_rate = turn_rate;
  want.facing_offset = facing;
  ParamMatch m;
  if (!index_->find({want}, &m).ok() || m.sample < 0) return false;
  const QualitySample& q = asset_->samples()[m.sample];
  // The sample anchors a neighbourhood the bake found valid: between it and
  // a grid neighbour that is valid too, solve for the parameters that give
  // the desired motion exactly; toward an invalid (or unknown) neighbour,
  // stay on the sample.
  const ParamBox& box = asset_->box();
  const auto samples = asset_->samples();
  const Cycle& c = asset_->cycle();
  const float cad = q.params.cadence;
  DeformParams t = q.params;
  const float s_exact = cad > 0.0f && v0_ > 0.0f ? speed / (cad * v0_) : q.params.stride;
  const float turn_exact = turn_rate * c.duration() / std::max(cad, 1e-3f);
  float lo[3] = {0.0f, 0.0f, 0.0f}, hi[3] = {0.0f, 0.0f, 0.0f};  // turn, stride, facing
  // Only samples that hold the whole grid have grid neighbours; a loaded box
  // may claim more, or more than int, points (fuzz finding, regression_test).
  const double grid =
      1.0 * box.turn.count * box.stride.count * box.facing.count * box.cadence.count;
  if (m.sample < grid && grid <= static_cast<double>(samples.size())) {
    int idx = m.sample;
    const int ic = idx % box.cadence.count;
    idx /= box.cadence.count;
    const int ifc = idx % box.facing.count;
    idx /= box.facing.count;
    const int is = idx % box.stride.count;
    const int it = idx / box.stride.count;
    const ParamAxis* axes[3] = {&box.turn, &box.stride, &box.facing};
    const int at[3] = {it, is, ifc};
    for (int axis = 0; axis < 3; ++axis) {
      const ParamAxis& ax = *axes[axis];
      if (ax.count < 2) continue;
      const float step = (ax.max - ax.min) / (ax.count - 1);
      for (int dir : {-1, 1}) {
        int nb[3] = {at[0], at[1], at[2]};
        nb[axis] += dir;
        if (nb[axis] < 0 || nb[axis] >= ax.count) continue;
        const QualitySample& n = samples[box.grid_index(nb[0], nb[1], nb[2], ic)];
        if (!n.valid() || n.quality < index_->options().min_quality) continue;
        (dir < 0 ? lo[axis] : hi[axis]) = step;
      }
    }
  }
  t.turn = std::clamp(turn_exact, q.params.turn - lo[0], q.params.turn + hi[0]);
  t.stride = std::max(0.0f, std::clamp(s_exact, q.params.stride - lo[1], q.params.stride + hi[1]));
  t.facing = std::clamp(facing, q.params.facing - lo[2], q.params.facing + hi[2]);
  out->params = t;
  out->quality = q.quality;
  out->speed = t.stride * cad * v0_;  // what these parameters give
  out->turn_rate = t.turn * cad / std::max(c.duration(), 1e-3f);
  return true;
}

void Controller::step(float h, Vec2 velocity, float heading) {
  float speed = glm::length(velocity);
  if (settings_.max_speed > 0.0f) speed = std::min(speed, settings_.max_speed);
  const bool want_stand = speed < settings_.stand_speed;
  if (want_stand) {
    if (state_ == LocomotionState::kWalking) {
      state_ = LocomotionState::kStopping;
      stand_at_ = next_stand_frame(u_);
    }
  } else {
    state_ = LocomotionState::kWalking;
    has_stop_target_ = false;
  }
  since_query_ += h;
  if (state_ == LocomotionState::kStanding) {
    // Standing still: nothing moves; the stride is at rest for a clean start.
    params_.stride = 0.0f;
    params_.turn = 0.0f;
    return;
  }
  if (settings_.mode == ControllerMode::kBaselineB0) {
    // B0: play the cycle faster or slower and yaw the root toward the travel
    // direction; the stride, turn and facing stay those of the source.
    const float travel = std::atan2(velocity.x, velocity.y);
    const float err = wrap_angle(travel - path_.heading);
    if (state_ == LocomotionState::kWalking)
      path_.heading = wrap_angle(path_.heading + std::clamp(settings_.turn_gain * err,
                                                            -settings_.max_turn_rate,
                                                            settings_.max_turn_rate) * h);
    const float sp = state_ == LocomotionState::kWalking ? speed : 0.0f;
    target_ = {0.0f, 1.0f, 0.0f, std::clamp(sp / std::max(v0_, 1e-3f), 0.2f, 3.0f)};
    quality_ = 0.0f;
  } else {
    update_target(velocity, heading);
  }
  // Smooth and rate-limit toward the target.
  const float alpha = 1.0f - std::exp(-h / settings_.smoothing_time);
  params_.stride = approach(params_.stride, target_.stride, alpha, settings_.stride_rate * h);
  params_.turn = approach(params_.turn, target_.turn, alpha, settings_.turn_rate * h);
  const float df = wrap_angle(target_.facing - params_.facing);
  params_.facing = wrap_angle(params_.facing +
                              std::clamp(df * alpha, -settings_.facing_rate * h,
                                         settings_.facing_rate * h));
  params_.cadence = approach(params_.cadence, target_.cadence, alpha, settings_.cadence_rate * h);
  params_.cadence = std::max(params_.cadence, 0.05f);

  const Cycle& c = asset_->cycle();
  const float n = static_cast<float>(c.frame_count);
  if (state_ == LocomotionState::kStopping && has_stop_target_) {
    // Fit the last step: the source root covers `src` metres from here to
    // the stand frame; scale it to the distance left.
    const float left = circular_span(u_, stand_at_, n);
    const RootFrame a = sample_root(c, u_);
    RootFrame b = sample_root(c, std::fmod(u_ + left, n));
    if (u_ + left >= n) {
      b.x += c.root[c.frame_count].x - c.root[0].x;
      b.z += c.root[c.frame_count].z - c.root[0].z;
    }
    const float src = std::hypot(b.x - a.x, b.z - a.z);
    const float need = glm::length(stop_target_ - path_.position);
    if (src > 1e-3f)
      params_.stride = std::clamp(need / src, 0.0f, std::max(1.5f * params_.stride, 0.5f));
    target_.stride = params_.stride;
  }
  float du = h * params_.cadence * c.fps;
  if (state_ == LocomotionState::kStopping) {
    const float left = circular_span(u_, stand_at_, n);
    if (du >= left) {
      du = left;
      state_ = LocomotionState::kStanding;
    }
  }
  advance_path(c, params_, u_, u_ + du, &path_);
  u_ = std::fmod(u_ + du, n);
  if (state_ == LocomotionState::kStanding) u_ = stand_at_;
  update_locks();
}

void Controller::update_locks() {
  for (int s = 0; s < kSideCount; ++s) {
    const Side side = static_cast<Side>(s);
    const PhaseState ph = phase_state(*asset_, side, u_);
    if (ph.phase == FootPhase::kFlying || ph.phase == FootPhase::kLanding) {
      locked_[s] = false;
    } else if (!locked_[s]) {
      locks_[s] = fk_lock_at(side, path_, params_, u_);
      // Where keep_legs_apart() had pushed the landing foot, if it had.
      if (push_[s].x * push_[s].x + push_[s].z * push_[s].z < 0.01f)  // at most 10 cm
        locks_[s].position += Vec3(push_[s].x, 0.0f, push_[s].z);
      locked_[s] = true;
    }
  }
}

Status Controller::tick(float dt, Vec2 desired_velocity, float desired_heading,
                        TickReport* report) {
  if (!std::isfinite(dt) || dt < 0.0f)
    return {StatusCode::kInvalidArgument, "tick: dt must be finite and >= 0"};
  if (!finite2(desired_velocity) || !std::isfinite(desired_heading))
    return {StatusCode::kInvalidArgument, "tick: desired velocity and heading must be finite"};
  TickReport r;
  if (dt > settings_.max_tick) {
    dt = settings_.max_tick;
    r.clamped = true;
  }
  desired_heading = wrap_angle(desired_heading);
  if (dt > 0.0f) {
    const int steps = std::max(1, static_cast<int>(std::ceil(dt / settings_.max_substep)));
    const float h = dt / steps;
    for (int i = 0; i < steps; ++i) step(h, desired_velocity, desired_heading);
    r.substeps = steps;
  }
  compute_pose();
  if (report) *report = r;
  return Status::Ok();
}

void Controller::compute_pose() {
  const Cycle& c = asset_->cycle();
  const int n = c.frame_count;
  const int i0 = std::min(static_cast<int>(u_), n - 1);
  const int i1 = (i0 + 1) % n;
  const float t = u_ - i0;
  const auto a = c.frame(i0);
  const auto b = c.frame(i1);
  const int j = c.joint_count();
  for (int k = 0; k < j; ++k) local_[k] = lerp(a[k], b[k], t);
  local_to_model_unchecked(c.skeleton.parents, local_, model_);
  root_ = ::gait::root_transform(c, params_, path_, u_);
  const Transform inv_root = inverse(root_);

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
    in[s].phase = phase_state(*asset_, side, u_);
    FootLock lock;
    if (in[s].phase.phase == FootPhase::kLanding) {
      // Predict where the foot will plant: the FK foot at the start of
      // Supporting, with the parameters held.
      PathState ahead = path_;
      advance_path(c, params_, u_, u_ + in[s].phase.frames_to_support, &ahead);
      lock = fk_lock_at(side, ahead, params_, u_ + in[s].phase.frames_to_support);
    } else if (locked_[s]) {
      lock = locks_[s];
    } else {
      lock = fk_lock_at(side, path_, params_, u_);
    }
    // Into root space, where the pose lives.
    in[s].lock = {transform_point(inv_root, lock.position),
                  glm::normalize(inv_root.rotation * lock.rotation), lock.source_rotation};
    in[s].fk_source_rotation = model_[l.foot].rotation;
    in[s].tip_local = g.tip != kNoJoint
                          ? glm::conjugate(model_[l.foot].rotation) *
                                (model_[g.tip].translation - model_[l.foot].translation)
                          : Vec3(0.0f);
  }
  if (settings_.mode != ControllerMode::kGait) {
    // Baselines: the feet are whatever the (deformed) animation does.
    for (int s = 0; s < kSideCount; ++s) {
      const LegJoints& l = c.legs.legs[s];
      FootState& fs = feet_[s];
      fs.phase = in[s].phase.phase;
      fs.locked = false;
      fs.ankle_position = transform_point(root_, model_[l.foot].translation);
      fs.ik_residual = 0.0f;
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
  {
    // Keep the swinging leg clear of the planted one through parameter
    // changes (fk[] holds the legs as lowered by the pelvis drop).
    float radii[kSideCount][3];
    for (int s = 0; s < kSideCount; ++s) {
      const LegGeometry& g = asset_->leg(static_cast<Side>(s));
      radii[s][0] = g.thigh_radius;
      radii[s][1] = g.shin_radius;
      radii[s][2] = g.foot_radius;
    }
    FootTarget before[kSideCount] = {rep.goal[0], rep.goal[1]};
    keep_legs_apart(fk, in, radii, settings_.leg_clearance, 3, set.soft_ik_start,
                    Vec3(0.0f, 0.0f, 1.0f), &rep);
    // A Landing foot plants where it was pushed to (update_locks()).
    for (int s = 0; s < kSideCount; ++s)
      push_[s] = root_.rotation * (rep.goal[s].position - before[s].position);
  }
  // Lower the body by the pelvis drop.
  if (rep.pelvis_drop > 0.0f) {
    for (int k = 0; k < j; ++k) {
      model_[k].translation.y -= rep.pelvis_drop;
      if (c.skeleton.parents[k] == kNoJoint) local_[k].translation.y -= rep.pelvis_drop;
    }
  }
  // Write the leg rotations as locals and refresh the legs' model space.
  for (int s = 0; s < kSideCount; ++s) {
    const Side side = static_cast<Side>(s);
    const LegJoints& l = c.legs.legs[s];
    for (int k : asset_->leg_chain(side)) {
      const int p = c.skeleton.parents[k];
      const Quat parent_rot = p == kNoJoint ? Quat(1, 0, 0, 0) : model_[p].rotation;
      if (k == l.upper || k == l.lower || k == l.foot) {
        const Quat want = k == l.upper   ? rep.leg[s].upper_rotation
                          : k == l.lower ? rep.leg[s].lower_rotation
                                         : rep.leg[s].foot_rotation;
        local_[k].rotation = glm::normalize(glm::conjugate(parent_rot) * want);
      }
      model_[k] = p == kNoJoint ? local_[k] : model_[p] * local_[k];
    }
    FootState& fs = feet_[s];
    fs.phase = in[s].phase.phase;
    fs.locked = locked_[s];
    fs.lock_position = locks_[s].position;
    fs.ankle_position = transform_point(root_, model_[l.foot].translation);
    fs.ik_residual = rep.leg[s].residual;
  }
}

}  // namespace gait
