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
#include <memory_resource>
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

// Which root the controller reports (root_transform(), root_delta()) and
// poses the body relative to. The pose in the world is the same either way.
enum class RootMotion : uint8_t {
  // On the ground under the hips, yawed with them: it sways 2-4 cm sideways
  // and a few degrees with every step.
  kPelvis = 0,
  // Along the path the steps make, without the sway: what an engine moves
  // its character capsule with. The deformed cycle's root chord (its
  // straight line from cycle start to end) integrated tick by tick, drawn
  // toward the pelvis root over seconds so that it never drifts; yawed to
  // the path heading plus the facing offset.
  kPath = 1,
};

struct ControllerSettings {
  ControllerMode mode = ControllerMode::kGait;
  RootMotion root_motion = RootMotion::kPelvis;
  // Cap on the desired speed (m/s); 0 = whatever the valid region allows.
  float max_speed = 0.0f;
  // Path steering: desired turn rate = turn_gain * heading error (1/s;
  // half of it within 10 degrees of the way), limited to max_turn_rate
  // (rad/s). At 1.2 m/s a 90-degree change of direction settles within 5
  // degrees in at most 0.75-0.85 s on the test clips and a reversal in
  // 1.23-1.45 s (tests/integration/steering_test.cpp prints them; with a
  // plain gain of 2.5 and 2.5 rad/s, 1.03-1.32 s and 1.67-2.0 s). Lower
  // them for a calmer walk: the faster a turn, the faster the joints move.
  float turn_gain = 5.0f;
  float max_turn_rate = 3.2f;
  // Parameters approach their target with this time constant (s) ...
  float smoothing_time = 0.12f;
  // ... and change at most this fast: stride scale per second, turn per
  // cycle (rad) per second, facing offset (rad) per second, cadence per second.
  float stride_rate = 3.0f;
  float turn_rate = 8.0f;
  float facing_rate = 4.0f;
  float cadence_rate = 1.5f;
  // Below this desired speed (m/s), or below the slowest walk the quality
  // space gives (ParamIndex::slowest_walk(): slower asked would walk
  // faster than asked), the character finishes its step and stands on both
  // feet.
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
  // A standing character asked to face more than this (rad) away from
  // where it faces turns in place: it steps round on the spot on the
  // tightest turn the quality space gives and stands again facing the
  // heading. 0 = it stands facing as it was (the steering report says the
  // heading is clamped); [0, pi].
  float turn_in_place_angle = 20.0f * kPi / 180.0f;
};

// kInvalidArgument when a setting is outside its range (Controller::create
// checks with it).
Status validate(const ControllerSettings& settings);

enum class LocomotionState { kWalking, kStopping, kStanding };

// Which part of a foot touches the ground (FootState::contact_part).
// Walking backward (Controller::walking_backward()) the contacts are played
// in reverse: Landing is kToe (the toe comes down first and holds) and
// Departing kHeel (the heel leaves last).
enum class FootContact : uint8_t {
  kNone = 0,  // Flying: in the air
  kHeel = 1,  // Landing: the heel has struck and the foot settles onto its lock
  kFoot = 2,  // Supporting: the whole foot, pinned at the ankle's lock
  kToe = 3,   // Departing: the heel rises and the foot pivots on its toe
};
const char* foot_contact_name(FootContact c);  // "none", "heel", "foot", "toe"

struct FootState {
  FootPhase phase = FootPhase::kFlying;
  // Pinned to the world this tick, and only then: Supporting with the posed
  // ankle within kPinTolerance of its lock, or Departing with the posed toe
  // within kPinTolerance (horizontally) of where it was planted and no more
  // than kToeOnGround above it.
  // A foot whose lock is out of the leg's reach, a toe that gives way to
  // keep the legs apart or has lifted, the baselines and the level of
  // detail without leg repair are not locked, nor, after a teleport() while
  // walking, a foot until it plants again (its next Supporting).
  bool locked = false;
  FootContact contact_part = FootContact::kNone;
  // How much the foot bears on the ground, 0..1, continuous through the
  // phases, for an engine that blends its own foot IK: 0 Flying; rising
  // over Landing as the foot settles onto its lock (the repair's own
  // blend); 1 Supporting; falling over Departing as the animation lifts
  // the toe (from kToeOnGround above its height when Departing began to
  // 4 cm), and 0 by the end of the phase in any case.
  float contact = 0.0f;
  // The contact point on the ground (world, y = 0): under the ankle's lock
  // (heel and whole foot), under the planted toe (toe); valid when locked,
  // and while in contact but not pinned the point under the posed ankle or
  // toe. A plant event's position is the heel's; a lift event's the toe's.
  Vec3 lock_position{0.0f};
  Vec3 ankle_position{0.0f};  // world, after repair
  float ik_residual = 0.0f;   // m the ankle misses its goal by
  static constexpr float kPinTolerance = 0.001f;  // m
  static constexpr float kToeOnGround = 0.01f;    // m
};

// Which way a large change of direction turns (Controller::set_turn_side).
enum class TurnSide : uint8_t {
  // The shorter way. A reversal (more than 150 degrees) that is already
  // turning hard keeps its side, so a change near 180 degrees does not flip
  // back and forth; one that starts from walking straight turns left in the
  // half cycle that starts as the left foot lands, right in the other.
  kShorter = 0,
  kLeft = 1,   // a change of more than 90 degrees turns left (about +Y) ...
  kRight = 2,  // ... or right; smaller ones always take the shorter way
};

// What the character does against what it was asked, after a tick, so that
// a game can react (slow down before a corner, say, or stop asking a facing
// the walk cannot hold).
struct SteeringReport {
  // Asked: the ground speed |desired velocity| (m/s); the turn rate the
  // heading error asks, as ControllerSettings::turn_gain gives it, before
  // max_turn_rate (rad/s, + left; 0 when not walking); the desired facing
  // (rad, world yaw).
  float asked_speed = 0.0f;
  float asked_turn_rate = 0.0f;
  float asked_heading = 0.0f;
  // Given: the ground speed and path turn rate of the parameters in use,
  // and the chest's facing averaged over the cycle (the path root's yaw
  // plus the upper body's twist; standing, where the chest faces).
  float given_speed = 0.0f;
  float given_turn_rate = 0.0f;
  float given_heading = 0.0f;
  // Clamped: what the controller is heading for falls short of what was
  // asked by more than the tolerances below, for good and not because it
  // is still on its way: the speed is capped (max_speed), slower than the
  // slowest walk (it stands) or outside the valid region; the turn rate is
  // over max_turn_rate or outside the valid region; the facing is outside
  // the valid region and the upper body's twist together, or asked of a
  // standing character that does not turn in place (within
  // ControllerSettings::turn_in_place_angle, or a heading its last turn in
  // place gave up on).
  bool speed_clamped = false;
  bool turn_rate_clamped = false;
  bool heading_clamped = false;
  static constexpr float kSpeedTolerance = 0.02f;      // m/s, plus 2 % of the speed
  static constexpr float kTurnRateTolerance = 0.05f;   // rad/s
  static constexpr float kHeadingTolerance = 2.0f * kPi / 180.0f;  // rad
};

// What a tick did besides moving.
struct TickReport {
  bool clamped = false;  // dt was longer than max_tick and was shortened
  int substeps = 0;
  // After the tick (all zero when a far character only gathered the dt:
  // ControllerLod::tick_interval).
  SteeringReport steering;
};

// How the reported root moved in the last tick: root_transform() now
// against root_transform() after the tick before (reset(), teleport() and
// set_position() start it afresh: they are not motion).
struct RootDelta {
  Vec2 translation{0.0f};  // world (x, z), m
  float yaw = 0.0f;        // rad, about +Y, (-pi, pi]
};

// A foot touching down or leaving the ground during a tick.
enum class FootEventType : uint8_t {
  kPlant = 0,  // the heel strikes (Landing starts; backward, the toe)
  kLift = 1,   // the toe leaves the ground (Flying starts; backward, the heel)
};
const char* foot_event_name(FootEventType t);  // "plant", "lift"

struct FootEvent {
  Side side = Side::kLeft;
  FootEventType type = FootEventType::kPlant;
  // Seconds into the tick, [0, dt] (after clamping to max_tick).
  float time = 0.0f;
  // The contact point on the ground (world, y = 0). A plant's: where the
  // foot will lock, the goal its Landing settles to (the FK ankle at the
  // start of Supporting with the parameters of the moment, as
  // FootState::lock_position when it locks; the same without leg repair);
  // in the baseline modes, the animated ankle's. A lift's: the toe's, where
  // the posed toe leaves the ground (held where it was planted until then).
  Vec3 position{0.0f};
  // Speed of the animated ankle over the world at that instant (m/s).
  float speed = 0.0f;
  FootPhase phase = FootPhase::kFlying;  // kLanding for a plant, kFlying for a lift
  float cycle_frame = 0.0f;              // where in the cycle (frames, [0, N))
};

// Level of detail, per controller, changed at any time (set_lod()).
struct ControllerLod {
  // Skip the leg repair (IK, leg clearance): the feet are the animation's
  // (FK), while the phases, locks and events go on as at full detail,
  // so that turning it off again is seamless within a step.
  bool skip_leg_repair = false;
  // Tick a far character at a lower rate: calls to tick() only gather dt
  // until this much (s) has passed, then advance it all at once (the pose,
  // root and events change only then). 0 = every call; [0, 1].
  float tick_interval = 0.0f;
};

// The state blob of Controller::save_state(): little-endian, as laid out in
// docs/c-api.md ("Saved state"). Its version changes with any change of
// layout; a blob of another version or another asset is refused.
inline constexpr uint32_t kControllerStateVersion = 7;

class Controller {
 public:
  // Fails on a null index or settings out of range (kInvalidArgument).
  // Everything the controller allocates, now and later, comes from `memory`
  // (the object itself included; the resource must outlive it); ticks
  // allocate nothing.
  static Result<std::unique_ptr<Controller>> create(
      std::shared_ptr<const ParamIndex> index, const ControllerSettings& settings = {},
      std::pmr::memory_resource* memory = std::pmr::get_default_resource());

  // A copy that ticks bit for bit as this one does, allocated from `memory`
  // (null: this controller's resource).
  Result<std::unique_ptr<Controller>> clone(std::pmr::memory_resource* memory = nullptr) const;
  // The controller's whole state (settings, level of detail, motion, feet,
  // pose, last tick's outputs) as a versioned byte blob: save_state() with
  // an empty span gives the size; *size gets the bytes needed, and with a
  // smaller non-empty `out` it fails with kOutOfRange (nothing written).
  Status save_state(std::span<uint8_t> out, size_t* size) const;
  size_t state_size() const;
  // Restores a blob of save_state(); the controller must be of the same
  // asset and index options. kCorrupt (bad tag, size or checksum),
  // kUnsupported (another version), kInvalidArgument (another asset or
  // index). On failure nothing changes.
  Status load_state(std::span<const uint8_t> blob);
  // Bytes this controller holds (the object and its arrays), all from its
  // memory resource.
  size_t memory_size() const;
  std::pmr::memory_resource* memory_resource() const { return resource_; }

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
  // World transform of the character's root (ground position and facing):
  // the pelvis root or the path root (ControllerSettings::root_motion).
  Transform root_transform() const { return out_root_; }
  // The other one, whichever is reported.
  Transform pelvis_root() const;
  Transform path_root() const;
  // The reported root's motion during the last tick.
  RootDelta root_delta() const { return root_delta_; }
  // The feet touching down and lifting off during the last tick, in time
  // order (at most kMaxFootEvents; events_dropped() counts any beyond).
  static constexpr int kMaxFootEvents = 32;
  std::span<const FootEvent> events() const { return {events_, static_cast<size_t>(event_count_)}; }
  int events_dropped() const { return events_dropped_; }
  // Which way a change of direction of more than 90 degrees turns; kept
  // until changed (reset() too keeps it), saved with the state.
  void set_turn_side(TurnSide side) { turn_side_ = side; }
  TurnSide turn_side() const { return turn_side_; }
  const ControllerLod& lod() const { return lod_; }
  // kInvalidArgument when tick_interval is outside [0, 1] or not finite.
  Status set_lod(const ControllerLod& lod);
  const ControllerSettings& settings() const { return settings_; }
  const FootState& foot(Side s) const { return feet_[static_cast<int>(s)]; }
  const DeformParams& params() const { return params_; }
  float quality() const { return quality_; }
  LocomotionState state() const { return state_; }
  // Where in the cycle (frames, [0, N)): of walking_asset()'s cycle, so walking
  // backward frame f is frame N - f of asset()'s.
  float cycle_frame() const { return u_; }
  Vec2 position() const { return path_.position; }
  float path_heading() const { return path_.heading; }
  // Current ground speed (m/s) and an estimate of the distance (m) it needs
  // to come to a stand from now.
  float speed() const;
  float stopping_distance() const;
  // Below this asked speed (m/s) the character stands rather than walk
  // faster than asked: ParamIndex::slowest_walk(), 0 for the playback
  // baseline (no quality space).
  float slowest_walk() const;
  int joint_count() const { return static_cast<int>(local_.size()); }
  // Where the chest faces (world yaw, rad): its forward direction
  // (MotionAsset::chest_forward()) in the pose; the root's facing for a
  // skeleton without a spine. The spine turns it toward the facing asked
  // where the legs cannot face that way.
  float chest_heading() const;
  float upper_body_twist() const { return twist_; }
  const ParamIndex& index() const { return backward_ ? *other_.index : *index_; }
  const MotionAsset& asset() const { return index().asset(); }
  // Walking backward now: the cycle played in reverse (ParamIndex::backward()).
  bool walking_backward() const { return backward_; }
  // The asset the character walks on now: asset(), or its backward walk.
  const MotionAsset& walking_asset() const { return *asset_; }

  // Where a stop should end (world x, z): while coming to a stand, the last
  // step's stride is fitted (at most 1.5 x the stride when the stop began)
  // so the root arrives there. Cleared by walking, reset() and teleport().
  void set_stop_target(Vec2 target) { stop_target_ = target; has_stop_target_ = true; }

  // Back to the start: standing at the origin facing +Z.
  void reset();
  // Moves the character (standing or not) without walking there. The feet
  // unlock. A walking (or stopping) character's stay unlocked, following
  // their animation, until each plants again at its next Supporting; a
  // standing one's plant at once where it now stands.
  Status teleport(Vec2 position, float heading);

  // Where the character really is (world x, z), for an engine that moves
  // its capsule itself (physics, collisions): the reported root is there at
  // once, the body follows over kFollowSeconds without a jump, the locked
  // feet stay where they are in the world, and a Landing or swinging foot
  // goes with the body. Finite values only.
  Status set_position(Vec2 position);
  static constexpr float kFollowSeconds = 0.2f;

  // The class allocates itself from the controller's memory resource.
  static void operator delete(void* p);

 private:
  // Its arrays come from `memory`; clone() copies into a new one with
  // operator= (which keeps each array's resource).
  explicit Controller(std::pmr::memory_resource* memory);
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = default;
  static void* operator new(size_t size, std::pmr::memory_resource* memory);
  static void operator delete(void* p, std::pmr::memory_resource* memory);
  void step(float h, Vec2 velocity, float heading);
  void update_target(Vec2 velocity, float heading);
  // The heading error to steer by, `travel` against the path: the shorter
  // way, or the turn side's.
  float turn_error(float travel) const;
  // The turn rate a heading error asks (before max_turn_rate).
  float steer_rate(float err) const;
  static constexpr float kFineBand = 10.0f * kPi / 180.0f;
  SteeringReport steering_report(Vec2 velocity, float heading) const;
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
  // then (a held foot where it was held).
  void update_locks(const PathState& before, float u_before, float du);
  // Where a Landing foot will plant: the FK foot at the start of its
  // Supporting, `ahead` frames after u, with the parameters held, from the
  // body's path `body` at u; the second form at u_ (the body's path is path_
  // plus body_lag_). compute_pose() steers the foot there and the plant
  // event reports it.
  FootLock landing_lock(Side s, PathState body, float u, float ahead) const;
  FootLock landing_lock(Side s, const PhaseState& ph) const;
  // A Flying foot's FootGoalInput::landing_offset (world): where its coming
  // Landing holds the ankle (landing_lock()) against the FK ankle when that
  // Landing starts, both with the parameters held, horizontal.
  Vec3 landing_offset(Side s, const PhaseState& ph) const;
  // feet_[s] from the posed foot (model_, root_) in phase `ph`: what
  // touches, how much, and whether it is pinned (only with `may_pin`: a
  // repaired foot that holds a lock). `tip_local` is the toe in the foot's
  // frame (FootGoalInput::tip_local).
  void report_foot(int s, const PhaseState& ph, const Vec3& tip_local, bool may_pin);
  void compute_pose(float dt = 0.0f);  // pose_body(), then the upper body's twist
  void pose_body(float dt);            // the sampled pose and the repaired legs
  // Orientation warping of the upper body: where the quality space has no
  // valid walk with the facing asked (walking sideways, say), the legs face
  // as far as it allows and the spine turns the chest the rest of the way.
  // twist_ is the chest's turn against the hips (rad, + left), shared
  // equally by the spine joints (MotionAsset::spine()), at most
  // kTwistPerJoint each and kMaxTwist in all. The bake does not judge it
  // (it moves no leg); these limits are its only bound.
  static constexpr float kTwistPerJoint = 45.0f * kPi / 180.0f;
  static constexpr float kMaxTwist = 90.0f * kPi / 180.0f;
  static constexpr float kTwistBand = 1.0f * kPi / 180.0f;
  float twist_goal(Vec2 velocity, float heading) const;
  void twist_upper_body();
  float twist_ = 0.0f;
  FootLock fk_lock_at(Side s, const PathState& path, const DeformParams& p, float u) const;
  // The same with the root transform at (path, u) already at hand.
  FootLock fk_lock_at(Side s, const Transform& root, float u) const;
  // The toe (the foot's tip) of a foot placed at `foot`, as the cycle
  // bends it at frame u; the ankle without a toe.
  Vec3 toe_at(Side s, const FootLock& foot, float u) const;
  // The two source frames around frame u (wrapped) and the blend between.
  struct FrameBlend {
    int i0, i1;
    float t;
  };
  FrameBlend frame_blend(float u) const;
  // Joint `joint` of the source cycle at frame u, in root space.
  Transform fk_model_at(int joint, float u) const;
  static constexpr int kStackJoints = 128;  // compute_pose()'s scratch fits the stack

  std::shared_ptr<const ParamIndex> index_;  // of the walk it walks now
  const MotionAsset* asset_ = nullptr;
  // What a walk derives from its index and asset (derive_walk()); the walk
  // not walked now is kept here (other_.index null: no backward walk).
  struct Walk {
    std::shared_ptr<const ParamIndex> index;
    float v0 = 0.0f;
    float stand_frames[2] = {0.0f, 0.0f};
    float stand_facing[2] = {0.0f, 0.0f};
    float chord_yaw = 0.0f;
  };
  Walk other_;
  bool backward_ = false;
  void derive_walk();  // v0_, stand_frames_, stand_facing_, chord_yaw_ of asset_
  void swap_walks();   // the walk and other_ change places
  // Asked to move more than kBackwardEnter away from the heading the chest
  // is to face, the character walks backward; less than kBackwardLeave, it
  // walks forward again (between them it keeps its walk: a strafe of 90
  // degrees is 45 from either, room for a follower's steering).
  static constexpr float kBackwardEnter = 135.0f * kPi / 180.0f;
  static constexpr float kBackwardLeave = 45.0f * kPi / 180.0f;
  bool wants_backward(Vec2 velocity, float speed, float heading) const;
  const MotionAsset* state_walk_ = nullptr;  // load_state(): the walk the state walks
  void turn_round();   // standing: to the other walk, the pose kept
  ControllerSettings settings_;
  float v0_ = 0.0f;  // neutral speed of the cycle (m/s)
  float stand_frames_[2] = {0.0f, 0.0f};
  // Where the chest faces when standing at each stand frame, against the
  // path heading (rad).
  float stand_facing_[2] = {0.0f, 0.0f};
  int next_stand(float u) const;  // which stand frame comes next from frame u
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
  // A foot that was Landing when the character came to a stand: held at the
  // lock it was landing on (locks_[s]), while standing and after, until it
  // plants there or lifts; its predicted lock would move with the stride,
  // which is at rest while standing.
  bool held_[kSideCount] = {false, false};
  FootLock locks_[kSideCount];
  // teleport(): the foot does not lock until it has been Flying or Landing
  // (its next plant).
  bool unplanted_[kSideCount] = {false, false};
  // The feet's phases at u = phases_u_, from update_locks(), for compute_pose().
  PhaseState phases_[kSideCount];
  float phases_u_ = -1.0f;
  Vec3 push_[kSideCount] = {Vec3(0.0f), Vec3(0.0f)};  // keep_legs_apart's, world (last pose)
  // The repair of each foot in the last pose: its goal against its FK foot,
  // horizontal, world. When a foot lifts, what it has becomes its air
  // offset, which decays to nothing over the first kAirDecay of Flying (a
  // smoothstep): the repair is never dropped in one tick. (Its height and
  // orientation are the animation's by the end of Departing.)
  static constexpr float kAirDecay = 0.5f;
  Vec3 repair_offset_[kSideCount] = {Vec3(0.0f), Vec3(0.0f)};
  Vec3 air_offset_[kSideCount] = {Vec3(0.0f), Vec3(0.0f)};
  // A Flying foot's aim at its landing in the last pose (landing_offset(),
  // world), kept while standing.
  Vec3 landing_offset_[kSideCount] = {Vec3(0.0f), Vec3(0.0f)};
  void clear_repair();  // reset(), teleport(), no repair: nothing to carry
  Outcome last_query_{};  // turn rate and facing offset of the last query
  float last_speed_ = -1.0f;
  Vec2 stop_target_{0.0f};
  bool has_stop_target_ = false;
  // Turning in place (ControllerSettings::turn_in_place_angle): walking at
  // kPivotSpeed toward the heading asked until the turn the last step has
  // left meets it (or within kPivotDone of it), then stopping.
  bool pivot_ = false;
  float pivot_time_ = 0.0f;  // s walked in this turn in place
  // The last turn in place gave up (kPivotMaxTime) on this heading asked
  // (cleared by walking and teleport()).
  bool pivot_failed_ = false;
  float pivot_failed_heading_ = 0.0f;
  static constexpr float kPivotMaxTime = 4.0f;                  // s
  static constexpr float kPivotSpeed = 0.3f;                    // m/s asked
  static constexpr float kPivotTurnRate = 3.0f;                 // rad/s asked, at most
  static constexpr float kPivotDone = 2.0f * kPi / 180.0f;      // rad
  // Where the body faces, averaged over a cycle: the path heading, the
  // source's askew chord, the facing offset and the upper body's twist.
  float facing_heading() const {
    return wrap_angle(path_.heading + chord_yaw_ + params_.facing + twist_);
  }
  // The path heading at which a stand at stand frame `stand` faces the
  // chest to `heading`.
  float pivot_aim(float heading, int stand) const;
  // The turn rate steering may ask: max_turn_rate, or kPivotTurnRate if
  // less while turning in place.
  float max_turn_rate() const;
  // The last turn in place gave up on a heading within turn_in_place_angle
  // of this one.
  bool gave_up_on(float heading) const;
  float stop_stride_limit_ = 1.5f;  // largest stride of the fitted last step
  TurnSide turn_side_ = TurnSide::kShorter;
  float since_query_ = 1e9f;
  float alpha_h_ = -1.0f;  // step(): the smoothing factor alpha_ for substep alpha_h_
  float alpha_ = 0.0f;
  // Outputs.
  std::pmr::vector<Transform> local_;
  std::pmr::vector<Transform> model_;
  std::pmr::vector<float> fk_scratch_;  // compute_pose()'s, for more than kStackJoints joints
  Transform root_;
  FootState feet_[kSideCount];

  // Engine integration (controller_engine.cpp): the reported root, root
  // motion, events, level of detail; and the saved state (controller_state.cpp).
  template <class Visitor>
  void visit_state(Visitor& v);  // every state member, once: save and load
  // tick(), before the substeps: clears the last tick's outputs; false when
  // the level of detail gathers this dt for later (else *dt is what to advance).
  bool begin_tick(float* dt);
  void finish_tick();              // tick(): after compute_pose()
  void after_step(float h, const PathState& before, float u_before, float du);  // step(): events, the path root
  FootEvent* add_event(int s, FootEventType type, float time, float u);  // null: dropped
  void reset_engine_state();       // reset() and teleport()
  bool repair_legs_now() const { return !lod_.skip_leg_repair; }
  Transform body_root() const;     // root_transform() of the path, plus the body's lag
  std::pmr::memory_resource* resource_ = nullptr;
  float substep_start_ = 0.0f;  // s into the tick where the current substep starts
  float gathered_ = 0.0f;       // lod_.tick_interval: dt gathered since the last advance
  ControllerLod lod_;
  PathState smooth_;            // the path root (RootMotion::kPath), heading = its yaw
  float chord_yaw_ = 0.0f;      // the cycle's root yaw averaged over its frames
  static constexpr float kMaxStraighten = 5.0f * kPi / 180.0f;  // update_target()
  Vec2 body_lag_{0.0f};         // set_position(): the body's offset from the path (world, m)
  Transform out_root_;          // what root_transform() reports
  Transform last_out_root_;     // ... after the tick before
  RootDelta root_delta_;
  bool on_ground_[kSideCount] = {true, true};  // events: each foot's contact after the last step
  FootEvent events_[kMaxFootEvents];
  int event_count_ = 0;
  int events_dropped_ = 0;
};

}  // namespace gait
