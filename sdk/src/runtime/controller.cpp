#include "gait/runtime/controller.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>

#include "gait/core/fk.h"

namespace gait {
namespace {

float approach(float value, float target, float alpha, float max_step) {
  const float step = std::clamp((target - value) * alpha, -max_step, max_step);
  return value + step;
}

bool finite2(const Vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

float smoothstep01(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

float horizontal_distance(const Vec3& a, const Vec3& b) {
  return glm::length(Vec2(a.x - b.x, a.z - b.z));
}

Vec3 on_ground(const Vec3& p) { return {p.x, 0.0f, p.z}; }

// Departing's contact weight falls as the source lifts its toe: from
// FootState::kToeOnGround above its height at the start of Departing to
// kToeOffGround, and over the last 30 % of the phase in any case, so that
// it is 0 when Flying starts.
constexpr float kToeOffGround = 0.04f;
constexpr float kContactForceFrom = 0.7f;
// Over the end of Departing (as its contact weight is forced down) the
// held toe gives way where it would end more than this far from its
// animated toe: a sharp turn swings the body round the toe, and the repair
// the foot then carried into the air (15-17 cm) was undone in a few ticks.
constexpr float kToeHoldSlack = 0.05f;  // m
// How fast a swinging foot's clearance push is let go once its leg no
// longer needs it.
constexpr float kPushRelease = 0.5f;  // m/s

}  // namespace

Status validate(const ControllerSettings& s) {
  if (s.root_motion != RootMotion::kPelvis && s.root_motion != RootMotion::kPath)
    return Status{StatusCode::kInvalidArgument, "controller settings: root_motion is not a RootMotion"};
  if (s.mode != ControllerMode::kGait && s.mode != ControllerMode::kPlaybackNoRepair &&
      s.mode != ControllerMode::kDeformNoRepair)
    return Status{StatusCode::kInvalidArgument, "controller settings: mode is not a ControllerMode"};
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
  if (!(s.turn_in_place_angle >= 0.0f && s.turn_in_place_angle <= kPi))
    return Status{StatusCode::kInvalidArgument,
                  "controller settings: turn_in_place_angle must be 0..pi rad"};
  // Bounded work per tick: at most max_tick / max_substep = 10,000 substeps.
  if (!(s.max_substep >= 1e-3f && s.max_substep <= 1.0f && s.max_tick <= 10.0f))
    return Status{StatusCode::kInvalidArgument,
                  "controller settings: max_substep must be 0.001..1 s and max_tick <= 10 s"};
  return Status::Ok();
}

Result<std::unique_ptr<Controller>> Controller::create(std::shared_ptr<const ParamIndex> index,
                                                       const ControllerSettings& s,
                                                       std::pmr::memory_resource* memory) {
  if (!index) return Status{StatusCode::kInvalidArgument, "controller: the ParamIndex is null"};
  if (!memory) return Status{StatusCode::kInvalidArgument, "controller: the memory resource is null"};
  GAIT_RETURN_IF_ERROR(validate(s));
  std::unique_ptr<Controller> c(new (memory) Controller(memory));
  c->index_ = std::move(index);
  c->asset_ = &c->index_->asset();
  c->settings_ = s;
  c->derive_walk();
  // The backward walk, when the index has one: derived the same way and
  // kept aside until the character turns round to it (turn_round()).
  if (c->index_->backward()) {
    c->other_.index = c->index_->backward();
    c->swap_walks();
    c->derive_walk();
    c->swap_walks();
  }
  const Cycle& cy = c->asset_->cycle();
  c->layout_ = std::allocate_shared<const PoseLayout>(
      std::pmr::polymorphic_allocator<PoseLayout>(memory), *c->asset_, memory);
  c->local_.resize(cy.joint_count());
  c->layout_->fill_constant_locals(*c->asset_, c->local_);
  if (cy.joint_count() > kStackJoints)
    c->fk_scratch_.resize(pose_scratch_floats(cy.joint_count()));
  c->model_.resize(cy.joint_count());
  c->reset();
  return c;
}

void Controller::derive_walk() {
  const Cycle& cy = asset_->cycle();
  v0_ = cy.cycle_length() / cy.duration();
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
    stand_frames_[found++] = std::fmod(f + 0.5f * (len - 1), static_cast<float>(n));
  }
  if (found == 0) {
    stand_frames_[0] = static_cast<float>(asset_->timeline(Side::kLeft).support_start);
    stand_frames_[1] = static_cast<float>(asset_->timeline(Side::kRight).support_start);
  } else if (found == 1) {
    stand_frames_[1] = stand_frames_[0];
  }
  // Where the chest faces at each stand frame, against the path heading:
  // the source root's yaw there and the chest's in the root frame.
  for (int k = 0; k < 2; ++k) {
    const float u = stand_frames_[k];
    float yaw = sample_root(cy, u).yaw;
    if (asset_->chest() != kNoJoint) {
      const Vec3 f = fk_model_at(asset_->chest(), u).rotation * asset_->chest_forward();
      yaw += std::atan2(f.x, f.z);
    }
    stand_facing_[k] = wrap_angle(yaw);
  }
  // The cycle's own mean facing over its frames, so that the path root faces
  // where the body does on average (a circular mean of the root yaws).
  float sx = 0.0f, sz = 0.0f;
  for (int i = 0; i < cy.frame_count; ++i) {
    sx += std::sin(cy.root[i].yaw);
    sz += std::cos(cy.root[i].yaw);
  }
  chord_yaw_ = std::atan2(sx, sz);
}

void Controller::swap_walks() {
  std::swap(index_, other_.index);
  asset_ = &index_->asset();
  // The index queries' caches name samples of the walk they were made in.
  for (ParamIndex::Context& q : queries_) q = {};
  last_query_ = {};
  since_query_ = 1e9f;
  std::swap(v0_, other_.v0);
  std::swap(chord_yaw_, other_.chord_yaw);
  for (int k = 0; k < 2; ++k) {
    std::swap(stand_frames_[k], other_.stand_frames[k]);
    std::swap(stand_facing_[k], other_.stand_facing[k]);
  }
}

void Controller::turn_round() {
  // The body stays where it is: the same pose at the mirrored frame, the
  // root where it was, each foot on the lock it stands on (a lock is the
  // foot as the cycle places it, the same in either walk).
  const Transform root = ::gait::root_transform(asset_->cycle(), params_, path_, u_);
  swap_walks();
  backward_ = !backward_;
  const Cycle& c = asset_->cycle();
  const float n = static_cast<float>(c.frame_count);
  u_ = wrap_frames(n - u_, n);
  stand_at_ = u_;
  params_.turn = -params_.turn;
  target_.turn = -target_.turn;
  path_.heading = wrap_angle(yaw_of(root.rotation) - sample_root(c, u_).yaw - params_.facing);
  for (int s = 0; s < kSideCount; ++s) {
    const bool down = locked_[s] || held_[s];
    const FootPhase ph = phase_state(*asset_, static_cast<Side>(s), u_).phase;
    // Landing holds the foot on the lock it stands on; a foot in contact
    // stays locked there.
    held_[s] = ph == FootPhase::kLanding && down;
    locked_[s] = ph != FootPhase::kLanding && ph != FootPhase::kFlying && down;
  }
  update_phases();
  pivot_ = false;
  pivot_failed_ = false;
}

bool Controller::wants_backward(Vec2 velocity, float speed, float heading) const {
  const float off = std::abs(wrap_angle(std::atan2(velocity.x, velocity.y) - heading));
  const bool want = off > (backward_ ? kBackwardLeave : kBackwardEnter);
  // Asked for less than either walk's slowest walk, it stands and keeps
  // the walk it has; otherwise it takes the walk the ask's direction calls
  // for (and stands there if that walk is faster than asked: a walk it can
  // do the other way must not keep it in the walk it has, standing).
  const float slowest = std::min(slowest_walk(), other_.index->slowest_walk());
  if (speed < std::max(settings_.stand_speed, slowest)) return backward_;
  return want;
}

void Controller::reset() {
  if (backward_) {  // as created: walking forward
    swap_walks();
    backward_ = false;
  }
  body_lag_ = Vec2(0.0f);
  twist_ = 0.0f;
  u_ = stand_frames_[0];
  stand_at_ = u_;
  path_ = {};
  params_ = {0.0f, 0.0f, 0.0f, 1.0f};
  target_ = params_;
  quality_ = 1.0f;
  state_ = LocomotionState::kStanding;
  for (bool& l : locked_) l = false;
  for (bool& h : held_) h = false;
  for (bool& f : unplanted_) f = false;
  clear_repair();
  since_query_ = 1e9f;
  has_stop_target_ = false;
  pivot_ = false;
  pivot_failed_ = false;
  for (Vec3& p : push_) p = Vec3(0.0f);
  update_locks();
  compute_pose();
  reset_engine_state();
}

Status Controller::teleport(Vec2 position, float heading) {
  if (!finite2(position) || !std::isfinite(heading))
    return {StatusCode::kInvalidArgument, "teleport: position and heading must be finite"};
  path_.position = position;
  twist_ = 0.0f;  // the chest faces the heading with the body
  // The world facing is path heading + theta(u) + facing offset.
  path_.heading = wrap_angle(heading - params_.facing - sample_root(asset_->cycle(), u_).yaw);
  for (bool& l : locked_) l = false;
  for (bool& h : held_) h = false;
  // A walking character's feet lock only when they plant again: a foot on
  // the ground follows its animation until it lifts (the ground it was
  // planted on is gone). A standing one is put down on both feet where it
  // now stands, as an engine spawns a character: unlocked, its first steps
  // would slide the support foot with its animation (up to 21 cm in the
  // path suite's strafes, which start with a teleport from a stand).
  for (bool& f : unplanted_) f = state_ != LocomotionState::kStanding;
  clear_repair();
  for (Vec3& p : push_) p = Vec3(0.0f);
  has_stop_target_ = false;  // it was where the character was going from elsewhere
  pivot_failed_ = false;
  body_lag_ = Vec2(0.0f);
  update_locks();
  compute_pose();
  reset_engine_state();
  return Status::Ok();
}

float Controller::slowest_walk() const {
  // The playback baseline has no quality space and walks at any speed.
  return settings_.mode == ControllerMode::kPlaybackNoRepair ? 0.0f : index_->slowest_walk();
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

int Controller::next_stand(float u) const {
  const float n = static_cast<float>(asset_->cycle().frame_count);
  const float a = circular_span(u, stand_frames_[0], n);
  const float b = circular_span(u, stand_frames_[1], n);
  return a <= b ? 0 : 1;
}

float Controller::max_turn_rate() const {
  // A turn in place asks no more than kPivotTurnRate: the tightest turns of
  // the quality space are its fastest cadences, whose legs whip.
  return pivot_ ? std::min(settings_.max_turn_rate, kPivotTurnRate) : settings_.max_turn_rate;
}

bool Controller::gave_up_on(float heading) const {
  return pivot_failed_ &&
         std::abs(wrap_angle(heading - pivot_failed_heading_)) <= settings_.turn_in_place_angle;
}

float Controller::pivot_aim(float heading, int stand) const {
  return wrap_angle(heading - stand_facing_[stand] - params_.facing - twist_);
}

FootLock Controller::fk_lock_at(Side s, const PathState& path, const DeformParams& p,
                                float u) const {
  return fk_lock_at(s, ::gait::root_transform(asset_->cycle(), p, path, u), u);
}

Controller::FrameBlend Controller::frame_blend(float u) const {
  const int n = asset_->cycle().frame_count;
  const float w = wrap_frames(u, static_cast<float>(n));
  const int i0 = std::min(static_cast<int>(w), n - 1);
  return {i0, (i0 + 1) % n, w - static_cast<float>(i0)};
}

Transform Controller::fk_model_at(int joint, float u) const {
  const FrameBlend f = frame_blend(u);
  return lerp(asset_->model(f.i0)[joint], asset_->model(f.i1)[joint], f.t);
}

FootLock Controller::fk_lock_at(Side s, const Transform& root, float u) const {
  const Transform m = fk_model_at(asset_->cycle().legs.leg(s).foot, u);
  return {transform_point(root, m.translation), glm::normalize(root.rotation * m.rotation),
          m.rotation};
}

Vec3 Controller::toe_at(Side s, const FootLock& foot, float u) const {
  const int tip = asset_->leg(s).tip;
  if (tip == kNoJoint) return foot.position;
  const Transform f = fk_model_at(asset_->cycle().legs.leg(s).foot, u);
  return foot.position +
         foot.rotation * (glm::conjugate(f.rotation) * (fk_model_at(tip, u).translation - f.translation));
}

float Controller::turn_error(float travel) const {
  float err = wrap_angle(travel - path_.heading);
  constexpr float kWide = 0.5f * kPi;               // the turn side's
  constexpr float kReversal = 150.0f * kPi / 180.0f;  // kShorter's side is kept
  float side = 0.0f;  // + left, - right, 0 the shorter way
  switch (turn_side_) {
    case TurnSide::kLeft: side = err < -kWide ? 1.0f : 0.0f; break;
    case TurnSide::kRight: side = err > kWide ? -1.0f : 0.0f; break;
    case TurnSide::kShorter:
      if (std::abs(err) <= kReversal) break;
      if (std::abs(last_query_.turn_rate) > 0.25f * settings_.max_turn_rate) {
        side = last_query_.turn_rate;  // already turning hard: keep the side
      } else {
        // From straight: by the step the command comes in, left in the
        // half cycle that starts as the left foot lands, right in the other
        // (so a reversal asked at a random time goes either way).
        const float n = static_cast<float>(asset_->cycle().frame_count);
        float since = u_ - static_cast<float>(asset_->timeline(Side::kLeft).stance_start);
        if (since < 0.0f) since += n;  // u_ and the stance start are in [0, n)
        side = since < 0.5f * n ? 1.0f : -1.0f;
      }
      break;
  }
  if (side > 0.0f && err < 0.0f) err += 2.0f * kPi;
  if (side < 0.0f && err > 0.0f) err -= 2.0f * kPi;
  return err;
}

float Controller::steer_rate(float err) const {
  // turn_gain x err beyond kFineBand; within it half the gain (continuous
  // at the band's edge): a large change of direction is taken fast, while
  // the few degrees a path or a fixed facing wanders by every step are
  // steered out calmly.
  const float a = std::abs(err);
  const float g = settings_.turn_gain;
  const float rate = a <= kFineBand ? 0.5f * g * a : 0.5f * g * kFineBand + g * (a - kFineBand);
  return std::copysign(rate, err);
}

SteeringReport Controller::steering_report(Vec2 velocity, float heading) const {
  SteeringReport r;
  const Cycle& c = asset_->cycle();
  const float asked = glm::length(velocity);
  r.asked_speed = asked;
  r.asked_heading = heading;
  r.given_speed = speed();
  const bool b0 = settings_.mode == ControllerMode::kPlaybackNoRepair;
  r.given_heading = state_ == LocomotionState::kStanding ? chest_heading() : facing_heading();
  if (state_ != LocomotionState::kWalking) {
    // Stopping or standing: asked to walk, it is slower than the slowest
    // walk; asked to face elsewhere, it does not, unless it turns in place
    // (ending one, or about to start one once it stands).
    r.speed_clamped = asked >= settings_.stand_speed;
    const float off = std::abs(wrap_angle(r.given_heading - heading));
    const bool turns = pivot_ || (settings_.turn_in_place_angle > 0.0f &&
                                  off > settings_.turn_in_place_angle && !gave_up_on(heading));
    r.heading_clamped = off > SteeringReport::kHeadingTolerance && !turns;
    return r;
  }
  // Turning in place, it walks the way it turns, on its way to a stand
  // facing as asked: nothing is clamped for good.
  const float travel =
      pivot_ ? pivot_aim(heading, next_stand(u_)) : std::atan2(velocity.x, velocity.y);
  r.asked_turn_rate = steer_rate(turn_error(travel));
  if (pivot_) {
    r.given_turn_rate = params_.turn * params_.cadence / c.duration();
    return r;
  }
  const float speed_tolerance = SteeringReport::kSpeedTolerance + 0.02f * asked;
  if (b0) {
    // The baseline yaws the path itself and plays the cycle at the speed.
    r.given_turn_rate = std::clamp(r.asked_turn_rate, -settings_.max_turn_rate,
                                   settings_.max_turn_rate);
    r.turn_rate_clamped = std::abs(r.asked_turn_rate) > settings_.max_turn_rate;
  } else {
    r.given_turn_rate = params_.turn * params_.cadence / c.duration();
    r.turn_rate_clamped = std::abs(target_.turn * target_.cadence / c.duration() -
                                   r.asked_turn_rate) > SteeringReport::kTurnRateTolerance;
  }
  r.speed_clamped =
      std::abs(target_.stride * target_.cadence * v0_ - asked) > speed_tolerance;
  r.heading_clamped =
      std::abs(wrap_angle(travel + chord_yaw_ + target_.facing + twist_goal(velocity, heading) -
                          heading)) > SteeringReport::kHeadingTolerance;
  return r;
}

void Controller::update_target(Vec2 velocity, float heading) {
  float speed = glm::length(velocity);
  if (settings_.max_speed > 0.0f) speed = std::min(speed, settings_.max_speed);
  float turn_rate = 0.0f, facing = params_.facing;
  if (state_ == LocomotionState::kWalking) {
    const float travel = std::atan2(velocity.x, velocity.y);
    // The body's yaw averages path heading + chord_yaw_ + facing over a
    // cycle (a source that walks a little askew of its hips has a chord_yaw_
    // of a few degrees): ask for the offset that faces it where it is told.
    facing = wrap_angle(heading - travel - chord_yaw_);
    turn_rate = std::clamp(steer_rate(turn_error(travel)), -max_turn_rate(), max_turn_rate());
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
  // The facing grid is coarse (20 degrees by default) and a sample whose
  // facing neighbour does not qualify is kept as it is: the few degrees of
  // chord_yaw_ that straighten the source's own askew walk are added here,
  // at most |chord_yaw_| (5 degrees at most) past the sample.
  // (A backward cycle's chord faces against the path: its askew part is
  // what it lacks of pi.)
  const float askew = asset_->cycle().backward ? wrap_angle(chord_yaw_ - kPi) : chord_yaw_;
  const float straighten = std::min(std::abs(askew), kMaxStraighten);
  target_.facing = wrap_angle(
      target_.facing +
      std::clamp(wrap_angle(facing - target_.facing), -straighten, straighten));
  quality_ = best.quality;
}

void Controller::step(float h, Vec2 velocity, float heading) {
  float speed = glm::length(velocity);
  if (settings_.max_speed > 0.0f) speed = std::min(speed, settings_.max_speed);
  // Slower than the slowest walk the quality space gives, the character
  // stands: it never walks faster than asked.
  // Asked to go the other way from where the chest is to face, the
  // character walks backward: it stops, turns round to its backward walk
  // where it stands, and goes on (and so back again).
  if (other_.index && settings_.mode == ControllerMode::kGait &&
      wants_backward(velocity, speed, heading) != backward_) {
    if (state_ == LocomotionState::kStanding) {
      turn_round();
    } else {
      velocity = Vec2(0.0f);
      speed = 0.0f;
    }
  }
  bool want_stand = speed < std::max(settings_.stand_speed, slowest_walk());
  const Cycle& c = asset_->cycle();
  const float n = static_cast<float>(c.frame_count);
  if (!want_stand) {
    pivot_ = false;
    pivot_failed_ = false;  // walking again: any heading may be tried anew
  } else if (pivot_ || state_ == LocomotionState::kStanding) {
    // Turning in place: a standing character asked to face more than
    // turn_in_place_angle away steps round on the spot, walking slowly on
    // the tightest turn the quality space gives toward the heading, and
    // stops as the turn its last step has left meets the heading. (Where
    // the chest faces standing is taken from the state, not the last pose:
    // a tick's later substeps would see the chest of the tick before.)
    if (state_ == LocomotionState::kStanding) {
      pivot_ = false;
      // How far the chest is from the heading: the path's turn to face it.
      const float off = wrap_angle(pivot_aim(heading, next_stand(u_)) - path_.heading);
      if (settings_.turn_in_place_angle > 0.0f && std::abs(off) > settings_.turn_in_place_angle &&
          !gave_up_on(heading)) {
        pivot_ = true;
        pivot_failed_ = false;
        pivot_time_ = 0.0f;
      }
    }
    if (pivot_ && state_ == LocomotionState::kWalking) {
      // A quality space that gives no turn at this speed would walk away
      // for ever: after kPivotMaxTime it stops, and does not try the same
      // heading again.
      pivot_time_ += h;
      if (pivot_time_ > kPivotMaxTime) {
        pivot_failed_ = true;
        pivot_failed_heading_ = heading;
      }
    }
    if (pivot_ && state_ != LocomotionState::kStopping && !pivot_failed_) {
      const int k = next_stand(u_);
      const float aim = pivot_aim(heading, k);
      const float err = turn_error(aim);
      const float rest = params_.turn * circular_span(u_, stand_frames_[k], n) / n;
      if (std::abs(err) > kPivotDone && (rest * err <= 0.0f || std::abs(rest) < std::abs(err))) {
        // Whatever facing offset the tight turn has, and no twist for it.
        speed = settings_.max_speed > 0.0f ? std::min(kPivotSpeed, settings_.max_speed)
                                           : kPivotSpeed;
        velocity = speed * Vec2(std::sin(aim), std::cos(aim));
        heading = wrap_angle(aim + chord_yaw_ + target_.facing);
        want_stand = false;
      }
    }
  }
  if (want_stand) {
    if (state_ == LocomotionState::kWalking) {
      state_ = LocomotionState::kStopping;
      stand_at_ = stand_frames_[next_stand(u_)];
      // The last step may stretch to reach a stop target, by at most half
      // the stride it had (0.5 at least, so a slow walk can still arrive).
      // Fixed for the whole stop: a bound relative to the current stride,
      // refitted every tick, would compound without limit.
      stop_stride_limit_ = std::max(1.5f * params_.stride, 0.5f);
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
    after_step(h, path_, u_, 0.0f);
    return;
  }
  if (settings_.mode == ControllerMode::kPlaybackNoRepair) {
    // B0: play the cycle faster or slower and yaw the root toward the travel
    // direction; the stride, turn and facing stay those of the source.
    const float err = turn_error(std::atan2(velocity.x, velocity.y));
    if (state_ == LocomotionState::kWalking)
      path_.heading = wrap_angle(path_.heading + std::clamp(steer_rate(err), -max_turn_rate(),
                                                            max_turn_rate()) * h);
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
  // The upper body makes up what the legs' facing falls short of, walking;
  // coming to a stand and standing it holds its twist.
  if (state_ == LocomotionState::kWalking) {
    const float goal = twist_goal(velocity, heading);
    const float dt = wrap_angle(goal - twist_);
    twist_ += std::clamp(dt * alpha, -settings_.facing_rate * h, settings_.facing_rate * h);
    if (goal == 0.0f && std::abs(twist_) < 1e-4f) twist_ = 0.0f;  // straight again: no twist to pose
  }

  if (state_ == LocomotionState::kStopping && pivot_) {
    // The last step of a turn in place turns just as far as is left (never
    // faster than it turned).
    const float left = circular_span(u_, stand_at_, n);
    const float limit = std::abs(params_.turn);
    const float err = turn_error(pivot_aim(heading, next_stand(u_)));  // the stand_at_ one
    if (left > 1e-3f) params_.turn = std::clamp(err * n / left, -limit, limit);
    target_.turn = params_.turn;
  }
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
  float du = h * params_.cadence * c.fps;
  if (state_ == LocomotionState::kStopping) {
    const float left = circular_span(u_, stand_at_, n);
    if (du >= left) {
      du = left;
      state_ = LocomotionState::kStanding;
      pivot_ = false;
    }
  }
  const PathState before = path_;
  const float u_before = u_;
  advance_path(c, params_, u_, u_ + du, &path_);
  u_ = fmod_frames(u_ + du, n);
  if (state_ == LocomotionState::kStanding) u_ = stand_at_;
  // (A foot still Landing when the character stands was held on the lock
  // it is landing on as it came down, update_phases(): standing puts the
  // stride at rest, which would move its predicted lock.)
  update_locks(before, u_before, du);
  after_step(h, before, u_before, du);
}

unsigned Controller::update_phases() {
  phases_u_ = u_;  // compute_pose() reuses the phases while u_ stays
  unsigned planting = 0;
  for (int s = 0; s < kSideCount; ++s) {
    const PhaseState ph = phases_[s] = phase_state(*asset_, static_cast<Side>(s), u_);
    if (ph.phase == FootPhase::kFlying || ph.phase == FootPhase::kLanding) {
      locked_[s] = false;
      unplanted_[s] = false;  // it plants at its next Supporting
    } else if (!locked_[s] && !unplanted_[s]) {
      planting |= 1u << s;
    }
    if (ph.phase == FootPhase::kFlying) held_[s] = false;
    // A foot that comes down is held where it will plant, as predicted
    // now: the swing has aimed it there, and the parameters changing during
    // the Landing no longer move the heel on the ground.
    if (ph.phase == FootPhase::kLanding && !held_[s]) {
      locks_[s] = landing_lock(static_cast<Side>(s), ph);
      // Backward, a Landing foot is on its toe, and a standing character's
      // stays where it stands (the lock predicted at rest is where the
      // source's toe would be when the foot is flat, not where it is).
      if (ph.backward && state_ == LocomotionState::kStanding) {
        PathState body = path_;
        body.position += body_lag_;  // relative to the body, as the lock (set_position())
        const Side side = static_cast<Side>(s);
        const Vec3 shift = toe_at(side, fk_lock_at(side, body, params_, u_), u_) -
                           toe_at(side, locks_[s], u_ + ph.frames_to_support);
        locks_[s].position += Vec3(shift.x, 0.0f, shift.z);
      }
      held_[s] = true;
    }
  }
  return planting;
}

void Controller::clear_repair() {
  for (int s = 0; s < kSideCount; ++s)
    repair_offset_[s] = air_offset_[s] = landing_offset_[s] = Vec3(0.0f);
}

FootLock Controller::landing_lock(Side s, PathState body, float u, float ahead) const {
  advance_path(asset_->cycle(), params_, u, u + ahead, &body);
  return fk_lock_at(s, body, params_, u + ahead);
}

Vec3 Controller::landing_offset(Side s, const PhaseState& ph) const {
  const FootTimeline& t = asset_->timeline(s);
  const float n = static_cast<float>(asset_->cycle().frame_count);
  const float landing = circular_span(static_cast<float>(t.stance_start),
                                      static_cast<float>(t.support_start), n);
  PathState body = path_;
  body.position += body_lag_;  // relative to the body (set_position())
  const FootLock lock = landing_lock(s, body, u_, ph.frames_to_support);
  const float ahead = std::max(ph.frames_to_support - landing, 0.0f);
  advance_path(asset_->cycle(), params_, u_, u_ + ahead, &body);
  const FootLock down = fk_lock_at(s, body, params_, u_ + ahead);
  // Backward the toe comes down first: it is the toe that is aimed, where
  // it will be when Supporting starts.
  const Vec3 d = ph.backward ? toe_at(s, lock, u_ + ph.frames_to_support) - toe_at(s, down, u_ + ahead)
                             : lock.position - down.position;
  return {d.x, 0.0f, d.z};
}

FootLock Controller::landing_lock(Side s, const PhaseState& ph) const {
  PathState body = path_;
  body.position += body_lag_;  // relative to the body (set_position())
  return landing_lock(s, body, u_, ph.frames_to_support);
}

void Controller::plant(int s, FootLock lock) {
  // Where keep_legs_apart() had pushed the landing foot, if it had (at most
  // 3 passes of 10 cm), so the foot plants without a jump.
  lock.position += Vec3(push_[s].x, 0.0f, push_[s].z);
  locks_[s] = lock;
  locked_[s] = true;
  held_[s] = false;
}

void Controller::update_locks() {
  const unsigned planting = update_phases();
  for (int s = 0; s < kSideCount; ++s)
    if (planting >> s & 1u) plant(s, fk_lock_at(static_cast<Side>(s), path_, params_, u_));
}

void Controller::update_locks(const PathState& before, float u_before, float du) {
  const unsigned planting = update_phases();
  const float n = static_cast<float>(asset_->cycle().frame_count);
  for (int s = 0; s < kSideCount; ++s) {
    if (!(planting >> s & 1u)) continue;
    if (held_[s]) {  // it plants where it was held
      plant(s, locks_[s]);
      continue;
    }
    const Side side = static_cast<Side>(s);
    // The lock is the FK foot at the moment Supporting began, which this
    // step passed `a` frames after u_before: where the Landing goal was
    // converging to. (The FK foot at u_ instead, up to a tick later, is
    // further along when the deformation moves the animated foot under the
    // planted one, as a strafe does.)
    const float a =
        circular_span(u_before, static_cast<float>(asset_->timeline(side).support_start), n);
    // Relative to the body, as the Landing goal was (set_position()).
    PathState at = a <= du ? before : path_;
    if (a <= du) advance_path(asset_->cycle(), params_, u_before, u_before + a, &at);
    at.position += body_lag_;
    plant(s, fk_lock_at(side, at, params_, a <= du ? u_before + a : u_));
  }
  // Over the end of Departing the toe lets go as its contact weight falls:
  // where the animated toe moves more than kToeHoldSlack away from the held
  // one, the held point follows that share of the growth, so the repair a
  // lifting foot carries into the air does not grow without bound while a
  // sharp turn swings the body round the toe.
  for (int s = 0; s < kSideCount; ++s) {
    if (!locked_[s] || phases_[s].phase != FootPhase::kDeparting || phases_[s].backward) continue;
    const float forced = smoothstep01((phases_[s].progress - kContactForceFrom) /
                                      (1.0f - kContactForceFrom));
    if (!(forced > 0.0f)) continue;
    const Side side = static_cast<Side>(s);
    const Cycle& cy = asset_->cycle();
    const int foot_joint = cy.legs.leg(side).foot;
    const int tip = asset_->leg(side).tip != kNoJoint ? asset_->leg(side).tip : foot_joint;
    const Vec3 tip_now = fk_model_at(tip, u_).translation;
    const Vec3 was = transform_point(::gait::root_transform(cy, params_, before, u_before),
                                     fk_model_at(tip, u_before).translation);
    const Vec3 now = transform_point(::gait::root_transform(cy, params_, path_, u_), tip_now);
    // The held toe is the lock's toe; a rigid shift of the lock moves it as
    // much. Only the growth of its distance from the animated toe beyond
    // kToeHoldSlack gives way (by the falling contact weight's share).
    const Transform foot = fk_model_at(foot_joint, u_);
    const Vec3 tip_local = glm::conjugate(foot.rotation) * (tip_now - foot.translation);
    const Vec3 held = locks_[s].position + locks_[s].rotation * tip_local;
    Vec3 o_was = held - was, o_now = held - now;
    o_was.y = o_now.y = 0.0f;
    const float d_now = glm::length(o_now);
    const float growth = d_now - std::max(glm::length(o_was), kToeHoldSlack);
    if (!(growth > 0.0f) || !(d_now > 1e-6f)) continue;
    const Vec3 shift = -o_now * (forced * growth / d_now);
    locks_[s].position.x += shift.x;
    locks_[s].position.z += shift.z;
  }
}

Status Controller::tick(float dt, Vec2 desired_velocity, float desired_heading,
                        TickReport* report) {
  if (!std::isfinite(dt) || dt < 0.0f)
    return {StatusCode::kInvalidArgument, "tick: dt must be finite and >= 0"};
  if (!finite2(desired_velocity) || !std::isfinite(desired_heading))
    return {StatusCode::kInvalidArgument, "tick: desired velocity and heading must be finite"};
  TickReport r;
  if (!begin_tick(&dt)) {  // a far character gathering time (ControllerLod::tick_interval)
    if (report) *report = r;
    return Status::Ok();
  }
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
    for (int i = 0; i < steps; ++i) {
      substep_start_ = static_cast<float>(i) * h;
      step(h, desired_velocity, desired_heading);
    }
    r.substeps = steps;
  }
  compute_pose(dt);
  finish_tick();
  if (report) {
    r.steering = steering_report(desired_velocity, desired_heading);
    *report = r;
  }
  return Status::Ok();
}

void Controller::compute_pose(float dt) {
  pose_body(dt);
  if (twist_ != 0.0f) twist_upper_body();
}

void Controller::twist_upper_body() {
  // Each spine joint turns by an equal share of the twist about the
  // vertical, so the chest turns by all of it; FK then refreshes everything
  // above the hips (arms, neck and head follow the chest).
  const std::span<const int> spine = asset_->spine();
  const std::vector<int>& parents = asset_->cycle().skeleton.parents;
  const Quat share = yaw_rotation(twist_ / static_cast<float>(spine.size()));
  for (const int k : spine)  // model_ still holds the untwisted pose here
    local_[k].rotation =
        glm::normalize(glm::inverse(model_[parents[k]].rotation) * share * model_[k].rotation);
  for (const int k : asset_->upper_body()) model_[k] = model_[parents[k]] * local_[k];
}

float Controller::twist_goal(Vec2 velocity, float heading) const {
  // What the legs' facing falls short of the asked one, within the spine's
  // limits: kTwistPerJoint per joint, kMaxTwist in all.
  const size_t n = asset_->spine().size();
  if (n == 0 || settings_.mode != ControllerMode::kGait) return 0.0f;
  // The first kTwistBand of a shortfall is left to the legs (it is within
  // SteeringReport::kHeadingTolerance): a walk that faces nearly as asked
  // does not twist (nor pay for it) for the legs' small facing offsets.
  const float limit = std::min(kMaxTwist, kTwistPerJoint * static_cast<float>(n));
  const float travel = std::atan2(velocity.x, velocity.y);
  const float shortfall = wrap_angle(heading - travel - chord_yaw_ - target_.facing);
  const float beyond = std::max(0.0f, std::abs(shortfall) - kTwistBand);
  return std::copysign(std::min(beyond, limit), shortfall);
}

float Controller::chest_heading() const {
  const Transform root = root_transform();
  const int chest = asset_->chest();
  if (chest == kNoJoint) return yaw_of(root.rotation);
  const Vec3 f = root.rotation * (model_[chest].rotation * asset_->chest_forward());
  return std::atan2(f.x, f.z);
}

void Controller::report_foot(int s, const PhaseState& ph, const Vec3& tip_local, bool may_pin) {
  const Side side = static_cast<Side>(s);
  const LegJoints& l = asset_->cycle().legs.legs[s];
  const int tip = asset_->leg(side).tip;
  FootState& fs = feet_[s];
  fs.phase = ph.phase;
  fs.ankle_position = transform_point(root_, model_[l.foot].translation);
  const FootLock& lock = locks_[s];
  const bool toe_was_pinned = fs.locked && fs.contact_part == FootContact::kToe;
  fs.locked = false;
  if (ph.backward && ph.phase == FootPhase::kLanding) {
    // Backward the toe comes down first and holds (foot_target()) while
    // the weight comes onto the foot.
    fs.contact_part = FootContact::kToe;
    fs.contact = smoothstep01(ph.progress);
    const Vec3 toe =
        tip != kNoJoint ? transform_point(root_, model_[tip].translation) : fs.ankle_position;
    const Vec3 planted = lock.position + lock.rotation * tip_local;
    fs.locked = may_pin && horizontal_distance(toe, planted) <= FootState::kPinTolerance &&
                toe.y - planted.y <= FootState::kToeOnGround;
    if (!(fs.locked && toe_was_pinned)) fs.lock_position = on_ground(fs.locked ? planted : toe);
    return;
  }
  if (ph.backward && ph.phase == FootPhase::kDeparting) {
    // ... and the heel leaves last: the ankle held over the lock while the
    // weight leaves the foot.
    fs.contact_part = FootContact::kHeel;
    fs.contact = 1.0f - smoothstep01(ph.progress);
    fs.lock_position = on_ground(fs.ankle_position);
    return;
  }
  switch (ph.phase) {
    case FootPhase::kFlying:
      // In the air; the contact point stays where the toe left the ground.
      fs.contact_part = FootContact::kNone;
      fs.contact = 0.0f;
      break;
    case FootPhase::kLanding:
      // Settling onto the lock: as far as the repair has blended it there.
      fs.contact_part = FootContact::kHeel;
      fs.contact = smoothstep01(ph.progress);
      fs.lock_position = on_ground(fs.ankle_position);
      break;
    case FootPhase::kSupporting:
      fs.contact_part = FootContact::kFoot;
      fs.contact = 1.0f;
      fs.locked =
          may_pin && glm::length(fs.ankle_position - lock.position) <= FootState::kPinTolerance;
      fs.lock_position = on_ground(fs.locked ? lock.position : fs.ankle_position);
      break;
    case FootPhase::kDeparting: {
      fs.contact_part = FootContact::kToe;
      // The source's toe lift since Departing began (root-space heights,
      // between the frames around u_).
      const int toe_joint = tip != kNoJoint ? tip : l.foot;
      const FrameBlend f = frame_blend(u_);
      const float y0 = asset_->model(f.i0)[toe_joint].translation.y;
      const float y1 = asset_->model(f.i1)[toe_joint].translation.y;
      const float lift = y0 + (y1 - y0) * f.t -
                         asset_->model(asset_->timeline(side).depart_start)[toe_joint].translation.y;
      const float lifted = smoothstep01((lift - FootState::kToeOnGround) /
                                        (kToeOffGround - FootState::kToeOnGround));
      const float forced =
          smoothstep01((ph.progress - kContactForceFrom) / (1.0f - kContactForceFrom));
      fs.contact = (1.0f - lifted) * (1.0f - forced);
      // Pinned while the posed toe is where it was planted and still down.
      const Vec3 toe =
          tip != kNoJoint ? transform_point(root_, model_[tip].translation) : fs.ankle_position;
      const Vec3 planted = lock.position + lock.rotation * tip_local;
      fs.locked = may_pin && !(forced > 0.0f) &&
                  horizontal_distance(toe, planted) <= FootState::kPinTolerance &&
                  toe.y - planted.y <= FootState::kToeOnGround;
      // (A pin's point is the one it began with: `planted` comes from the
      // posed toe's offset in the foot, which varies by float round-off.)
      if (!(fs.locked && toe_was_pinned)) fs.lock_position = on_ground(fs.locked ? planted : toe);
      break;
    }
  }
}

void Controller::pose_body(float dt) {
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
  root_ = body_root();
  const Transform inv_root = inverse(root_);

  LegPose fk[kSideCount];
  FootGoalInput in[kSideCount];
  Vec3 fk_foot[kSideCount];  // the animated ankles, root space, before any pelvis drop
  for (int s = 0; s < kSideCount; ++s) {
    const Side side = static_cast<Side>(s);
    const LegJoints& l = c.legs.legs[s];
    const LegGeometry& g = asset_->leg(side);
    fk_foot[s] = model_[l.foot].translation;
    fk[s].upper = model_[l.upper];
    fk[s].lower = model_[l.lower];
    fk[s].foot = model_[l.foot];
    fk[s].tip = g.tip != kNoJoint ? model_[g.tip].translation : model_[l.foot].translation;
    in[s].phase = phases_u_ == u_ ? phases_[s] : phase_state(*asset_, side, u_);
    if (in[s].phase.phase == FootPhase::kFlying) {
      // A Flying foot's goal is its FK pose (foot_target() reads no lock):
      // the FK foot stands in, nothing is sampled.
      in[s].lock = {model_[l.foot].translation, model_[l.foot].rotation, model_[l.foot].rotation};
      // What the repair held when the foot lifted, decaying in the air.
      if (feet_[s].phase != FootPhase::kFlying) air_offset_[s] = repair_offset_[s];
      const float x = std::clamp(in[s].phase.progress / kAirDecay, 0.0f, 1.0f);
      const float w = 1.0f - x * x * (3.0f - 2.0f * x);
      if (w > 0.0f)
        in[s].air_offset = inv_root.rotation * (w * air_offset_[s]);
      else
        air_offset_[s] = Vec3(0.0f);
      // Where the swing aims, as the body moves; standing, the stride is at
      // rest and the aim stays where it was.
      if (landing_aim(in[s].phase.progress) <= 0.0f)
        landing_offset_[s] = Vec3(0.0f);
      else if (state_ != LocomotionState::kStanding)
        landing_offset_[s] = landing_offset(side, in[s].phase);
      in[s].landing_offset = inv_root.rotation * landing_offset_[s];
    } else {
      in[s].hold_to_lift = true;
      FootLock lock;
      if (in[s].phase.phase == FootPhase::kLanding) {
        // Where the foot will plant (or was held when the character stood).
        lock = held_[s] ? locks_[s] : landing_lock(side, in[s].phase);
      } else if (locked_[s]) {
        lock = locks_[s];
      } else {
        lock = fk_lock_at(side, root_, u_);  // root_ is the root at (path_, u_)
      }
      // Into root space, where the pose lives.
      in[s].lock = {transform_point(inv_root, lock.position),
                    glm::normalize(inv_root.rotation * lock.rotation), lock.source_rotation};
    }
    in[s].fk_source_rotation = model_[l.foot].rotation;
    in[s].tip_local = g.tip != kNoJoint
                          ? glm::conjugate(model_[l.foot].rotation) *
                                (model_[g.tip].translation - model_[l.foot].translation)
                          : Vec3(0.0f);
  }
  if (settings_.mode != ControllerMode::kGait || !repair_legs_now()) {
    // Baselines, and the level of detail without leg repair: the feet are
    // whatever the (deformed) animation does, and nothing is pinned.
    for (int s = 0; s < kSideCount; ++s) {
      report_foot(s, in[s].phase, in[s].tip_local, false);
      feet_[s].ik_residual = 0.0f;
    }
    // No leg clearance without the repair: a foot that plants meanwhile
    // plants where its animation is.
    for (Vec3& p : push_) p = Vec3(0.0f);
    clear_repair();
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
  float radii[kSideCount][3];
  for (int s = 0; s < kSideCount; ++s) asset_->leg(static_cast<Side>(s)).radii(radii[s]);
  // keep_legs_apart() moves only the leg leg_to_move() names; with both
  // feet alike (double support) it only measures, and when no pair of
  // capsules is closer than the clearance it changes nothing either: skip it
  // then (legs_clear() gives the same answer).
  const int swing = leg_to_move(in);
  const Vec3 pushed_before[kSideCount] = {push_[0], push_[1]};
  const FootTarget unpushed[kSideCount] = {rep.goal[0], rep.goal[1]};
  if (swing < 0 || legs_clear(fk, rep, radii, swing, settings_.leg_clearance)) {
    for (Vec3& p : push_) p = Vec3(0.0f);
  } else {
    // Keep the swinging leg clear of the planted one through parameter
    // changes (fk[] holds the legs as lowered by the pelvis drop).
    keep_legs_apart(fk, in, radii, settings_.leg_clearance, 3, set.soft_ik_start,
                    Vec3(0.0f, 0.0f, 1.0f), &rep);
    // A Landing foot plants where it was pushed to (update_locks()).
    for (int s = 0; s < kSideCount; ++s)
      push_[s] = root_.rotation * (rep.goal[s].position - unpushed[s].position);
  }
  // A swinging foot's push is let go at a limited rate, not dropped when its
  // leg has passed the other: it leaves the swing as it came in.
  for (int s = 0; s < kSideCount; ++s) {
    if (in[s].phase.phase != FootPhase::kFlying) continue;
    const float was = glm::length(pushed_before[s]);
    const float keep = was - kPushRelease * dt;
    if (!(keep > glm::length(push_[s]) + 1e-4f)) continue;
    FootTarget goal = unpushed[s];
    const Vec3 carried = pushed_before[s] * (keep / was);
    goal.position += inv_root.rotation * carried;
    LegSolve solved;
    if (!solve_leg(fk[s], goal, set.soft_ik_start, Vec3(0.0f, 0.0f, 1.0f), &solved).ok()) continue;
    rep.goal[s] = goal;
    rep.leg[s] = solved;
    push_[s] = carried;
  }
  // A toe held through Departing gives way where it would bring the legs
  // into each other (a sharp turn swings the body over it): its goal slides
  // toward the animated foot just far enough (give_way()) to clear them, and
  // stays held when even the animated foot would not.
  for (int s = 0; s < kSideCount; ++s) {
    if (!in[s].hold_to_lift || in[s].phase.phase != FootPhase::kDeparting ||
        in[s].phase.backward)
      continue;
    if (legs_clear(fk, rep, radii, s, 0.0f)) continue;
    // (fk[] is lowered by the pelvis drop; the goals are not.)
    const Vec3 from = rep.goal[s].position,
               animated = fk[s].foot.translation + Vec3(0.0f, rep.pelvis_drop, 0.0f);
    LegRepair trial = rep;
    auto clear_at = [&](float t) {
      FootTarget goal = rep.goal[s];
      goal.position = from + (animated - from) * t;
      if (!solve_leg(fk[s], goal, set.soft_ik_start, Vec3(0.0f, 0.0f, 1.0f), &trial.leg[s]).ok())
        return false;
      trial.goal[s] = goal;
      return legs_clear(fk, trial, radii, s, 0.0f);
    };
    if (clear_at(give_way(clear_at))) rep = trial;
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
    // (Backward, a Landing foot stands on its toe, held where it plants.)
    report_foot(s, in[s].phase, in[s].tip_local,
                locked_[s] || (in[s].phase.backward && held_[s]));
    feet_[s].ik_residual = rep.leg[s].residual;
    // The repair this foot has now, carried into the air when it lifts:
    // horizontal (its height and orientation are the animation's by then,
    // and an offset down would take the swing into the ground).
    repair_offset_[s] = root_.rotation * (rep.goal[s].position - fk_foot[s]);
    repair_offset_[s].y = 0.0f;
  }
}

}  // namespace gait
