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

// kStopping: finishing the last step (slowing down), then bringing the
// other foot down beside the planted one; kStanding: both feet planted under
// the hips, nothing moves.
enum class LocomotionState { kWalking, kStopping, kStanding };

// Which part of a foot holds it to the world.
enum class FootContact : uint8_t {
  kNone = 0,       // in the air, or free (after a teleport)
  kHeel = 1,       // Landing: the heel down, the foot settling about it
  kWholeFoot = 2,  // Supporting, and standing
  kToe = 3,        // Departing and lifting: the toe down, the heel risen
};
const char* foot_contact_name(FootContact c);  // "none", "heel", "foot", "toe"

struct FootState {
  FootPhase phase = FootPhase::kFlying;  // standing: kSupporting
  // Pinned to the world now: the heel, the whole foot or the toe holds the
  // foot where it was planted (contact_part says which).
  bool locked = false;
  FootContact contact_part = FootContact::kNone;
  // How much the foot bears on the ground, 0..1, for engines that blend a
  // foot IK of their own: rises through Landing, 1 from Supporting to
  // toe-off, falls to 0 as the toe lifts.
  float contact = 0.0f;
  // The contact point on the ground (world, y = 0) under the part that
  // holds the foot: the ankle's for the heel, the middle of ankle and toe for
  // the whole foot, the toe's for the toe. Valid when locked.
  Vec3 lock_position{0.0f};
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
  // Moves the character without walking there. A walking character's feet
  // unlock until each plants again; a standing one stands there.
  Status teleport(Vec2 position, float heading);

 private:
  Controller() = default;
  void step(float h, Vec2 velocity, float heading);
  void update_target(Vec2 velocity, float heading);
  // Stopping: where the stop ends, and how fast the cycle slows into it.
  void begin_stop();
  float stop_rate(float left) const;  // frames per second with `left` frames to go
  // The facing offset is tried as asked and halved up to this many times
  // (update_target()); each try has its own query context.
  static constexpr int kFacingRetries = 6;
  ParamIndex::Context queries_[kFacingRetries];

  // What each foot remembers from one tick to the next (world space).
  struct FootMemory {
    FootLock lock;       // the planted foot of this stance (pinned)
    bool pinned = false;
    Vec3 landing_offset{0.0f};  // reaching and Landing (leg_solver.h)
    SwingPlan swing;     // the start of its swing (to and to_rate are made each tick)
  };
  FootMemory memory_[kSideCount];
  // The feet's phases at u_ (and so at phases_u_), for compute_pose().
  void update_phases();
  // Events of a step from (before, u_before) by du frames: a foot that left
  // the ground starts its swing plan from the toe it held; a foot whose
  // swing ended decides where it will plant.
  void step_feet(const PathState& before, float u_before, float du);
  void open_swing(int s, const PathState& at, float u);
  void close_swing(int s, const PathState& at, float u);
  // Where foot s will plant, from the path `at` at phase u with the
  // parameters held, and the landing offset that takes it there.
  void predict_landing(int s, const PathState& at, float u, FootLock* lock, Vec3* offset) const;
  // The goal input of foot s now (in world space); fk_* are the animated
  // foot's now.
  FootGoalInput goal_input(int s, const Transform& fk_foot, const Vec3& tip_local) const;
  // Standing: the goal of each foot (world), and the settling of the foot
  // brought down beside the planted one.
  void begin_settle();
  void restart_from_stand();
  FootTarget stand_goal(int s) const;
  void compute_pose();
  float next_stand_frame(float u) const;
  static constexpr int kStackJoints = 128;  // compute_pose()'s scratch fits the stack

  std::shared_ptr<const ParamIndex> index_;
  const MotionAsset* asset_ = nullptr;
  ControllerSettings settings_;
  float v0_ = 0.0f;  // neutral speed of the cycle (m/s)
  std::shared_ptr<const PoseLayout> layout_;  // of asset_'s cycle (immutable)
  // State.
  float u_ = 0.0f;
  PathState path_;
  DeformParams params_;
  DeformParams target_;
  float quality_ = 1.0f;
  LocomotionState state_ = LocomotionState::kStanding;
  float stand_at_ = 0.0f;      // the frame the stop ends on
  float stop_from_ = 0.0f;     // frames to go when the stop began ...
  float stop_rate_ = 0.0f;     // ... and the cycle's rate then (frames/s)
  // The cycle plays at cadence * rate_scale_: 1 walking, eased in from 0 at
  // a start, slowing to 0 into a stop.
  float rate_scale_ = 0.0f;
  // How long the foot brought down beside the other takes (s).
  static constexpr float kSettleSeconds = 0.3f;
  // The settling foot (brought down beside the other; -1: none), how far it
  // is (0..1), and where its goal was (world) when it began.
  int settle_foot_ = -1;
  float settled_ = 0.0f;
  FootTarget settle_from_;
  // Standing: each foot's goal in root space (the root does not move).
  FootTarget stand_[kSideCount];
  PhaseState phases_[kSideCount];
  float phases_u_ = -1.0f;
  Vec3 push_[kSideCount] = {Vec3(0.0f), Vec3(0.0f)};  // keep_legs_apart's, world (last pose)
  // How fast (m/s) the push may change, and the tick compute_pose() ends
  // (0 outside a tick: reset and teleport do not move it).
  static constexpr float kPushSpeed = 1.0f;
  float tick_seconds_ = 0.0f;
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
