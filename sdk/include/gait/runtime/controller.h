// Controller: one character walking where it is steered. Each tick takes a
// desired velocity and heading, finds the nearest valid deformation in the
// shared ParamIndex (ParamIndex::solve), smooths and rate-limits it,
// advances the cycle, integrates the deformed root, samples the pose
// (pose_sampler.h) and repairs the feet per phase (leg_solver.h) with locks
// that carry across cycle boundaries. The controller owns the state machine
// (walking, stopping, standing), the path and the locks. One Controller per
// character; any number of them share one ParamIndex (and its asset) across
// threads. tick() does not allocate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "gait/core/math.h"
#include "gait/core/status.h"
#include "gait/runtime/deformation.h"
#include "gait/runtime/leg_solver.h"
#include "gait/runtime/param_index.h"
#include "gait/runtime/pose_sampler.h"

namespace gait {

// How the controller moves the character. The two modes without foot
// repair are the baselines Gait is measured against (labelled B0 and B1 in
// reports): what engines do by default, and the deformations alone.
enum class ControllerMode {
  kGait,               // nearest valid deformation + per-phase foot locking + IK
  kPlaybackNoRepair,   // B0: playback-rate speed change + yaw steering, FK feet
  kDeformNoRepair,     // B1: the paper's deformations, FK feet (no locking, no IK)
};

struct ControllerSettings {
  ControllerMode mode = ControllerMode::kGait;
  // Cap on the desired speed (m/s); 0 = whatever the valid region allows.
  float max_speed = 0.0f;
  // Path steering: desired turn rate = turn_gain * heading error (1/s),
  // limited to max_turn_rate (rad/s).
  float turn_gain = 2.5f;
  float max_turn_rate = 2.5f;
  // Parameters approach their target with this time constant (s) ...
  float smoothing_time = 0.12f;
  // ... and change at most this fast: stride scale per second, turn per
  // cycle (rad) per second, facing offset (rad) per second, cadence per second.
  float stride_rate = 3.0f;
  float turn_rate = 8.0f;
  float facing_rate = 4.0f;
  float cadence_rate = 1.5f;
  // Below this desired speed (m/s) the character finishes its step and
  // stands on both feet.
  float stand_speed = 0.05f;
  // A tick longer than this (s) is split into substeps ...
  float max_substep = 1.0f / 60.0f;
  // ... and a tick longer than this (s) is clamped to it (tick() reports it).
  float max_tick = 0.5f;
  // The ParamIndex is asked again when the desired outcome moved or after
  // this long (s).
  float requery_interval = 0.1f;
  // The swinging leg is kept this far (m) from the other one (capsules of
  // the asset's leg radii): its foot is pushed sideways by the shortfall
  // (keep_legs_apart, leg_solver.h). 0 only stops interpenetration; [0, 0.1].
  float leg_clearance = 0.02f;
};

enum class LocomotionState { kWalking, kStopping, kStanding };

struct FootState {
  FootPhase phase = FootPhase::kFlying;
  bool locked = false;        // planted in the world
  Vec3 lock_position{0.0f};   // world, valid when locked
  Vec3 ankle_position{0.0f};  // world, after repair
  float ik_residual = 0.0f;   // m the ankle misses its goal by
};

// What a tick did besides moving.
struct TickReport {
  bool clamped = false;  // dt was longer than max_tick and was shortened
  int substeps = 0;
};

class Controller {
 public:
  // Fails on a null index or settings out of range (kInvalidArgument).
  static Result<std::unique_ptr<Controller>> create(std::shared_ptr<const ParamIndex> index,
                                                    const ControllerSettings& settings = {});

  // Advances by dt seconds (>= 0; 0 only refreshes the pose) toward the
  // desired world velocity (x, z in m/s) and facing heading (rad, yaw about
  // +Y, 0 faces +Z). Non-finite or negative inputs are refused with
  // kInvalidArgument and change nothing; no NaN ever reaches the outputs.
  Status tick(float dt, Vec2 desired_velocity, float desired_heading,
              TickReport* report = nullptr);

  // Pose after the last tick: local joint transforms, and model-space ones
  // relative to root_transform(). Both hold joint_count() entries.
  std::span<const Transform> local_pose() const { return local_; }
  std::span<const Transform> model_pose() const { return model_; }
  // World transform of the character's root (ground position and facing).
  Transform root_transform() const { return root_; }
  const FootState& foot(Side s) const { return feet_[static_cast<int>(s)]; }
  const DeformParams& params() const { return params_; }
  float quality() const { return quality_; }
  LocomotionState state() const { return state_; }
  float cycle_frame() const { return u_; }  // where in the cycle (frames, [0, N))
  Vec2 position() const { return path_.position; }
  float path_heading() const { return path_.heading; }
  // Current ground speed (m/s) and an estimate of the distance (m) it needs
  // to come to a stand from now.
  float speed() const;
  float stopping_distance() const;
  int joint_count() const { return static_cast<int>(local_.size()); }
  const ParamIndex& index() const { return *index_; }
  const MotionAsset& asset() const { return index_->asset(); }

  // Where a stop should end (world x, z): while coming to a stand, the last
  // step's stride is fitted (at most 1.5 x the stride when the stop began)
  // so the root arrives there. Cleared by walking, reset() and teleport().
  void set_stop_target(Vec2 target) { stop_target_ = target; has_stop_target_ = true; }

  // Back to the start: standing at the origin facing +Z.
  void reset();
  // Moves the character (standing or not) without walking there; feet unlock.
  Status teleport(Vec2 position, float heading);

 private:
  Controller() = default;
  void step(float h, Vec2 velocity, float heading);
  void update_target(Vec2 velocity, float heading);
  // The facing offset is tried as asked and halved up to this many times
  // (update_target()); each try has its own query context.
  static constexpr int kFacingRetries = 6;
  ParamIndex::Context queries_[kFacingRetries];

  // The feet's phases at u_; a foot that is Supporting or Departing and not
  // yet locked gets bit s of the result (it plants now).
  unsigned update_phases();
  // Plants foot s at `lock` (plus the push keep_legs_apart() gave it).
  void plant(int s, FootLock lock);
  // Phases and locks at u_: a foot that plants locks where its FK foot is
  // now (reset, teleport).
  void update_locks();
  // Phases and locks after a step from (before, u_before) by du frames: a
  // foot whose Supporting began within the step locks where its FK foot was
  // then.
  void update_locks(const PathState& before, float u_before, float du);
  void compute_pose();
  FootLock fk_lock_at(Side s, const PathState& path, const DeformParams& p, float u) const;
  // The same with the root transform at (path, u) already at hand.
  FootLock fk_lock_at(Side s, const Transform& root, float u) const;
  float next_stand_frame(float u) const;
  static constexpr int kStackJoints = 128;  // compute_pose()'s scratch fits the stack

  std::shared_ptr<const ParamIndex> index_;
  const MotionAsset* asset_ = nullptr;
  ControllerSettings settings_;
  float v0_ = 0.0f;  // neutral speed of the cycle (m/s)
  float stand_frames_[2] = {0.0f, 0.0f};
  std::shared_ptr<const PoseLayout> layout_;  // of asset_'s cycle (immutable)
  // State.
  float u_ = 0.0f;
  PathState path_;
  DeformParams params_;
  DeformParams target_;
  float quality_ = 1.0f;
  LocomotionState state_ = LocomotionState::kStanding;
  float stand_at_ = 0.0f;
  bool locked_[kSideCount] = {false, false};
  FootLock locks_[kSideCount];
  // The feet's phases at u = phases_u_, from update_locks(), for compute_pose().
  PhaseState phases_[kSideCount];
  float phases_u_ = -1.0f;
  Vec3 push_[kSideCount] = {Vec3(0.0f), Vec3(0.0f)};  // keep_legs_apart's, world (last pose)
  Outcome last_query_{};  // turn rate and facing offset of the last query
  float last_speed_ = -1.0f;
  Vec2 stop_target_{0.0f};
  bool has_stop_target_ = false;
  float stop_stride_limit_ = 1.5f;  // largest stride of the fitted last step
  float since_query_ = 1e9f;
  float alpha_h_ = -1.0f;  // step(): the smoothing factor alpha_ for substep alpha_h_
  float alpha_ = 0.0f;
  // Outputs.
  std::vector<Transform> local_;
  std::vector<Transform> model_;
  std::vector<float> fk_scratch_;  // compute_pose()'s, for more than kStackJoints joints
  Transform root_;
  FootState feet_[kSideCount];
};

}  // namespace gait
