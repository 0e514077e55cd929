#include "gait/runtime/controller.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace gait {
namespace {

// A stop ends at a foot's passing frame at least this long ahead at the
// current rate, so that the cycle slows down over at least this time.
constexpr float kStopMinSeconds = 0.3f;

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
  // Bounded work per tick: at most max_tick / max_substep = 10,000 substeps.
  if (!(s.max_substep >= 1e-3f && s.max_substep <= 1.0f && s.max_tick <= 10.0f))
    return Status{StatusCode::kInvalidArgument,
                  "controller settings: max_substep must be 0.001..1 s and max_tick <= 10 s"};
  std::unique_ptr<Controller> c(new Controller());
  c->index_ = std::move(index);
  c->asset_ = &c->index_->asset();
  c->settings_ = s;
  const Cycle& cy = c->asset_->cycle();
  c->v0_ = cy.cycle_length() / cy.duration();
  c->layout_ = std::make_shared<const PoseLayout>(*c->asset_);
  c->local_.resize(cy.joint_count());
  c->layout_->fill_constant_locals(*c->asset_, c->local_);
  if (cy.joint_count() > kStackJoints)
    c->fk_scratch_.resize(pose_scratch_floats(cy.joint_count()));
  c->model_.resize(cy.joint_count());
  c->reset();
  return c;
}

void Controller::reset() {
  // Standing with the left foot brought down beside the right one.
  u_ = asset_->timeline(Side::kLeft).passing;
  stand_at_ = u_;
  path_ = {};
  params_ = {0.0f, 0.0f, 0.0f, 1.0f};
  target_ = params_;
  quality_ = 1.0f;
  rate_scale_ = 0.0f;
  since_query_ = 1e9f;
  has_stop_target_ = false;
  for (Vec3& p : push_) p = Vec3(0.0f);
  const float n = static_cast<float>(asset_->cycle().frame_count);
  for (int s = 0; s < kSideCount; ++s) {
    const FootTimeline& t = asset_->timeline(static_cast<Side>(s));
    memory_[s] = {};
    memory_[s].swing.end = circular_span(static_cast<float>(t.flight_start), t.swing_end, n);
  }
  update_phases();
  root_ = ::gait::root_transform(asset_->cycle(), params_, path_, u_);
  // The right foot planted as animated; the left one stands beside it.
  const FkFoot right = fk_foot_at(*asset_, Side::kRight, params_, path_, u_);
  memory_[static_cast<int>(Side::kRight)].lock = lock_of(right);
  memory_[static_cast<int>(Side::kRight)].pinned = true;
  settle_foot_ = static_cast<int>(Side::kLeft);
  begin_settle();
  settled_ = 1.0f;
  state_ = LocomotionState::kStanding;
  compute_pose();
}

Status Controller::teleport(Vec2 position, float heading) {
  if (!finite2(position) || !std::isfinite(heading))
    return {StatusCode::kInvalidArgument, "teleport: position and heading must be finite"};
  path_.position = position;
  // The world facing is path heading + theta(u) + facing offset.
  path_.heading = wrap_angle(heading - params_.facing - sample_root(asset_->cycle(), u_).yaw);
  for (Vec3& p : push_) p = Vec3(0.0f);
  has_stop_target_ = false;  // it was where the character was going from elsewhere
  if (settle_foot_ < 0) {
    // Walking: nothing holds the feet until each plants again; a foot in
    // the air follows its animation.
    for (FootMemory& m : memory_) {
      m.pinned = false;
      const float start = m.swing.start, end = m.swing.end;
      m.swing = {};
      m.swing.start = start;
      m.swing.end = end;
    }
  }
  // Stopping or standing: the stand is in root space and moves along.
  update_phases();
  compute_pose();
  return Status::Ok();
}

float Controller::speed() const {
  return params_.stride * params_.cadence * v0_ * rate_scale_;
}

float Controller::stopping_distance() const {
  const Cycle& c = asset_->cycle();
  const float n = static_cast<float>(c.frame_count);
  if (state_ == LocomotionState::kStanding || settle_foot_ >= 0) return 0.0f;
  const float to =
      state_ == LocomotionState::kStopping ? stand_at_ : next_stand_frame(u_);
  // The path covers the same frames at any rate: the source root's metres
  // per frame times the stride.
  return params_.stride * v0_ / c.fps * circular_span(u_, to, n);
}

float Controller::next_stand_frame(float u) const {
  const Cycle& c = asset_->cycle();
  const float n = static_cast<float>(c.frame_count);
  const float least = kStopMinSeconds * std::max(params_.cadence * rate_scale_, 0.0f) * c.fps;
  const float at[kSideCount] = {asset_->timeline(Side::kLeft).passing,
                                asset_->timeline(Side::kRight).passing};
  const float d0 = circular_span(u, at[0], n), d1 = circular_span(u, at[1], n);
  // The nearer one that leaves room to slow down; else the farther.
  const bool ok0 = d0 >= least, ok1 = d1 >= least;
  if (ok0 && ok1) return d0 <= d1 ? at[0] : at[1];
  if (ok0 != ok1) return ok0 ? at[0] : at[1];
  return d0 >= d1 ? at[0] : at[1];
}

void Controller::begin_stop() {
  state_ = LocomotionState::kStopping;
  stand_at_ = next_stand_frame(u_);
  const float n = static_cast<float>(asset_->cycle().frame_count);
  stop_from_ = std::max(circular_span(u_, stand_at_, n), 1e-3f);
  stop_rate_ = params_.cadence * rate_scale_ * asset_->cycle().fps;
  // The last step may stretch to reach a stop target, by at most half the
  // stride it had (0.5 at least, so a slow walk can still arrive). Fixed
  // for the whole stop: a bound relative to the current stride, refitted
  // every tick, would compound without limit.
  stop_stride_limit_ = std::max(1.5f * params_.stride, 0.5f);
}

float Controller::stop_rate(float left) const {
  // A constant deceleration from the rate the stop began with to rest at
  // the stand frame: rate^2 proportional to the frames left.
  return stop_rate_ * std::sqrt(std::clamp(left / stop_from_, 0.0f, 1.0f));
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
  ParamSolution best;
  float best_err = 0.0f;
  for (int tries = 0; tries < kFacingRetries; ++tries) {
    const float f = facing * std::ldexp(1.0f, -tries);
    ParamSolution c;
    if (!index_->solve(speed, turn_rate, f, &queries_[tries], &c).ok()) break;  // no sample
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
  if (best.sample < 0) return;  // no sample: keep the current target
  target_ = best.params;
  quality_ = best.quality;
}

void Controller::step(float h, Vec2 velocity, float heading) {
  float speed = glm::length(velocity);
  if (settings_.max_speed > 0.0f) speed = std::min(speed, settings_.max_speed);
  const bool want_stand = speed < settings_.stand_speed;
  if (want_stand) {
    if (state_ == LocomotionState::kWalking) begin_stop();
  } else if (state_ != LocomotionState::kWalking) {
    if (settle_foot_ >= 0) restart_from_stand();  // the stop had ended: step off
    state_ = LocomotionState::kWalking;
    has_stop_target_ = false;
  }
  since_query_ += h;
  if (settle_foot_ >= 0) {
    // At the stand frame: the other foot comes down, then nothing moves;
    // the stride is at rest for a clean start.
    settled_ = std::min(1.0f, settled_ + h / kSettleSeconds);
    if (settled_ >= 1.0f) state_ = LocomotionState::kStanding;
    params_.stride = 0.0f;
    params_.turn = 0.0f;
    rate_scale_ = 0.0f;
    return;
  }
  if (settings_.mode == ControllerMode::kPlaybackNoRepair) {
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
  if (h != alpha_h_) {  // substeps of a tick, and most ticks, share h
    alpha_h_ = h;
    alpha_ = 1.0f - std::exp(-h / settings_.smoothing_time);
  }
  const float alpha = alpha_;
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
    RootFrame b = sample_root(c, fmod_frames(u_ + left, n));
    if (u_ + left >= n) {
      b.x += c.root[c.frame_count].x - c.root[0].x;
      b.z += c.root[c.frame_count].z - c.root[0].z;
    }
    const float src = std::hypot(b.x - a.x, b.z - a.z);
    // The distance left along the way the root is going (a target behind
    // or beside the character does not stretch the step).
    const Vec2 ahead(std::sin(path_.heading), std::cos(path_.heading));
    const float need = std::max(0.0f, glm::dot(stop_target_ - path_.position, ahead));
    if (src > 1e-3f) params_.stride = std::clamp(need / src, 0.0f, stop_stride_limit_);
    target_.stride = params_.stride;
  }
  // The cycle's rate: the cadence's, eased in from a stand, slowing into a stop.
  float du;
  bool arrived = false;
  if (state_ == LocomotionState::kStopping) {
    const float left = circular_span(u_, stand_at_, n);
    du = h * stop_rate(left);
    rate_scale_ = stop_rate(left) / std::max(params_.cadence * c.fps, 1e-6f);
    if (du >= left || left < 1e-3f) {
      du = left;
      arrived = true;
    }
  } else {
    rate_scale_ = approach(rate_scale_, 1.0f, alpha, h / settings_.smoothing_time);
    du = h * params_.cadence * rate_scale_ * c.fps;
  }
  const PathState before = path_;
  const float u_before = u_;
  advance_path(c, params_, u_, u_ + du, &path_);
  u_ = fmod_frames(u_ + du, n);
  if (arrived) u_ = stand_at_;
  step_feet(before, u_before, du);
  if (arrived) begin_settle();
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
    const int steps = dt <= settings_.max_substep  // one substep: skip the ceil
                          ? 1
                          : std::max(1, static_cast<int>(std::ceil(dt / settings_.max_substep)));
    const float h = dt / steps;
    for (int i = 0; i < steps; ++i) step(h, desired_velocity, desired_heading);
    r.substeps = steps;
  }
  tick_seconds_ = dt;
  compute_pose();
  tick_seconds_ = 0.0f;
  if (report) *report = r;
  return Status::Ok();
}

}  // namespace gait
