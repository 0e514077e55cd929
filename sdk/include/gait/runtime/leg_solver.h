// Foot repair per phase (docs/concepts.md, "Foot repair"), shared by the
// quality bake and the run-time controller so both judge and play the same
// motion. While the source says a foot is in contact, the point that holds
// it does not move; the offset between the repaired foot and the animated
// (FK) one is never dropped, but carried through the air:
//   Landing     the ankle comes to rest where it plants (horizontally) as
//               it settles down to the ground, its height as animated;
//   Supporting  the lock, fixed in world space;
//   Departing   the toe held where it was planted while the foot turns
//               about it with the animation's heel rise;
//   Flying      swinging (from toe-off until ankle and toe come back within
//               kNearGround of the ground): FK plus an offset going from the
//               held toe's to the one that lands the ankle on the lock to
//               come, a cubic Hermite in position and rate (SwingPlan);
//               reaching: FK plus that landing offset, coming down as
//               animated.
// The goal is continuous in position and velocity through every phase (for
// an FK foot that is itself smooth). Then two-bone IK puts the ankle on the
// goal with the foot's orientation kept. Allocation-free.
#pragma once

#include <cstdint>

#include "gait/core/math.h"
#include "gait/core/status.h"
#include "gait/runtime/capsule.h"
#include "gait/runtime/cycle.h"
#include "gait/runtime/deformation.h"

namespace gait {

class MotionAsset;

// World (or model) transforms of one leg at one instant.
struct LegPose {
  Transform upper;  // hip joint of the leg
  Transform lower;  // knee
  Transform foot;   // ankle
  Vec3 tip{0.0f};   // toe or foot tip position (for the foot capsule)
};

struct FootTarget {
  Vec3 position{0.0f};
  Quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
};

// Where a Flying foot is in the air.
enum class AirStage : uint8_t {
  kSwinging = 0,  // from toe-off to FootTimeline::swing_end: high enough to move freely
  kReaching = 1,  // after it: coming down to where it will plant
};

// Where foot `s` is in its phase at cycle phase u (frames, any real value):
// the phase, and the progress through it in [0, 1).
struct PhaseState {
  FootPhase phase = FootPhase::kFlying;
  float progress = 0.0f;
  float frames_to_support = 0.0f;  // Landing and Flying: frames until Supporting starts
  float frames_to_landing = 0.0f;  // Flying: frames until Landing starts
  AirStage air = AirStage::kSwinging;  // Flying only
  float air_progress = 0.0f;           // Flying: through its AirStage, [0, 1]
  float swing_frames = 0.0f;           // Flying: frames from toe-off to swing_end
  float frames_into_swing = 0.0f;      // Flying: frames since toe-off
  float flying_frames = 0.0f;          // Flying: frames from toe-off to Landing
};
PhaseState phase_state(const MotionAsset& asset, Side s, float u);

// A planted foot: where the ankle is locked in the world, with the foot's
// root-space rotation at the moment of locking (to replay the heel rise).
struct FootLock {
  Vec3 position{0.0f};
  Quat rotation{1.0f, 0.0f, 0.0f, 0.0f};         // world
  Quat source_rotation{1.0f, 0.0f, 0.0f, 0.0f};  // root space, at lock time
};

// How a foot crosses the air: its goal is the animated (FK) foot plus an
// offset that goes from `from` (rate `from_rate`) where the plan starts,
// `start` frames after toe-off, to `to` (rate `to_rate`) `end` frames after
// toe-off (FootTimeline::swing_end for a step, Landing's start for a foot
// that steps off from a stand late in its swing); rates are per frame, so
// the curve does not depend on the cadence. The goal's rotation goes from
// from_rotation * FK's to FK's.
struct SwingPlan {
  float start = 0.0f;
  float end = 0.0f;
  Vec3 from{0.0f};
  Vec3 from_rate{0.0f};
  Vec3 to{0.0f};
  Vec3 to_rate{0.0f};
  Quat from_rotation{1.0f, 0.0f, 0.0f, 0.0f};
};
// The offset and the rotation of the plan `frames_into_swing` frames after
// toe-off (clamped to the plan's ends).
Vec3 swing_offset(const SwingPlan& plan, float frames_into_swing);
Quat swing_rotation(const SwingPlan& plan, float frames_into_swing);
// Whether the plan still moves the foot at that point (else it is reaching).
inline bool in_swing(const SwingPlan& plan, float frames_into_swing) {
  return frames_into_swing < plan.end;
}

// The animated foot of one side in the world: ankle, toe (the foot's tip;
// the ankle without one) and rotation, and the foot's root-space rotation.
struct FkFoot {
  Vec3 ankle{0.0f};
  Vec3 toe{0.0f};
  Quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  Quat source_rotation{1.0f, 0.0f, 0.0f, 0.0f};
};
// At phase u, the path being `path` at phase u.
FkFoot fk_foot_at(const MotionAsset& asset, Side s, const DeformParams& p, const PathState& path,
                  float u);
// At phase u >= u0, the path being `path` at u0, the parameters held.
FkFoot fk_foot_ahead(const MotionAsset& asset, Side s, const DeformParams& p, PathState path,
                     float u0, float u);
// The lock of a foot planted as animated.
FootLock lock_of(const FkFoot& fk);
// Where a stance plants the foot, from the animated foot where its Landing
// starts and where its Supporting starts: the ankle kPlantAt of the way from
// the one to the other (the animation's ankle settles forward as the foot
// rolls flat over the heel), facing as at the Supporting start.
inline constexpr float kPlantAt = 0.5f;
FootLock plant_lock(const FkFoot& at_landing, const FkFoot& at_support);
// The foot's tip in the foot's own frame at cycle frame `frame` (the
// ankle-to-toe vector; zero without a tip).
Vec3 tip_in_foot(const MotionAsset& asset, Side s, int frame);

// The plan's start at toe-off from a toe held by `lock` (fk: the animated
// foot there): the goal starts where the held toe is, leaving at the
// animation's own speed (the offset starts at rest: a goal that started at
// rest would have to catch the animation up later in the swing, at up to
// twice its speed). Sets start, from, from_rate, from_rotation; `end` is
// the caller's.
void swing_from_held_toe(const FootLock& lock, const Vec3& tip_local, const FkFoot& fk,
                         SwingPlan* plan);
// The horizontal offset that puts the ankle on `lock` when Landing starts
// (fk: the animated foot there): the plan's end, and the landing offset.
Vec3 landing_offset(const FootLock& lock, const FkFoot& fk);

// Everything one foot's goal depends on at one instant.
struct FootGoalInput {
  PhaseState phase;
  // The planted foot of this stance: the one to come while reaching and
  // Landing, the lock while Supporting and Departing. Unused in the swing.
  FootLock lock;
  // False when nothing holds the foot (after a teleport, until it plants
  // again): outside the swing the goal is then the FK foot.
  bool pinned = true;
  SwingPlan swing;             // Flying, while in_swing()
  Vec3 landing_offset{0.0f};   // reaching and Landing (landing_offset())
  float ankle_clearance = 0.0f;  // the FK ankle's height above its lowest (m)
  Quat fk_source_rotation;     // the foot's root-space rotation in the cycle now
  Vec3 tip_local{0.0f};        // toe in the foot's frame
};

// The goal of the ankle (see the top of this file). `fk` is the deformed
// FK foot; `in.lock` and `in.swing` are in the same space, with +Y up
// (world, or the root space at the same instant).
FootTarget foot_target(const FootGoalInput& in, const FootTarget& fk);

// How far (m) the hip must come down (along -Y) so that `goal` lies within
// `reach` of it; 0 when it already does. When no drop can bring it in reach
// (the goal is too far away horizontally) the drop that brings it closest.
float pelvis_drop_needed(const Vec3& hip, const Vec3& goal, float reach);

// The distance from the hip at which solve_leg() starts to soften: the leg's
// soft-IK start, but never below the FK leg's own extension.
float soft_reach(const LegPose& fk, float soft_start);

struct LegSolve {
  Quat upper_rotation;  // new world rotations
  Quat lower_rotation;
  Quat foot_rotation;   // = the goal's rotation
  Vec3 knee{0.0f};
  Vec3 ankle{0.0f};     // where the ankle ended (goal minus residual)
  Vec3 tip{0.0f};
  float residual = 0.0f;  // |ankle - goal| (m): soft IK or out of reach
  bool reached = true;
};

// Two-bone IK of one leg toward `goal`. Soft IK starts at
// max(soft_start * reach, the FK leg's own extension), so a goal the animation
// itself reaches is met exactly. `forward` (unit, ground plane) is the knee
// direction used when the FK knee is straight. `fk_tip_local` is the tip in
// the FK foot's frame.
Status solve_leg(const LegPose& fk, const FootTarget& goal, float soft_start,
                 const Vec3& forward, LegSolve* out);

struct LegRepair {
  LegSolve leg[kSideCount];
  FootTarget goal[kSideCount];
  float pelvis_drop = 0.0f;  // m the body was lowered
};

// The per-phase foot repair of both legs at one instant: goals from the
// phases, a pelvis drop (up to max_drop m; 0 = off) that brings the goals
// within the legs' soft reach, then IK. `fk` is the animated legs (any space
// with Y up) and is lowered in place by the drop. The bake and the run-time
// controller both call this, so they judge and play the same motion.
Status repair_legs(LegPose fk[kSideCount], const FootGoalInput in[kSideCount],
                   float soft_start, float max_drop, const Vec3& forward, LegRepair* out);

// The leg keep_legs_apart() may move: the Flying one, else a Landing one
// against a planted (Supporting, Departing) one; -1 when both feet are
// alike (both planted, both in the air), where it only measures.
int leg_to_move(const FootGoalInput in[kSideCount]);

// Run-time clearance between the legs (the controller's, after
// repair_legs): the quality space was measured with the parameters held, and
// a change of parameters mid-step can bring the swinging leg into the
// planted one. The leg that moves is leg_to_move()'s; when a capsule of it comes
// within `clearance` (m) of a capsule of the other leg, its foot goal is
// pushed sideways (horizontally, away from the other leg) by the shortfall
// and the leg solved again, up to `iterations` times. The push grows
// continuously from zero as the gap closes (a soft barrier), so it adds no
// pop. Returns the smallest separation left (m; < 0 still penetrating).
// radii[s] = {thigh, shin, foot}. No allocation.
float keep_legs_apart(const LegPose fk[kSideCount], const FootGoalInput in[kSideCount],
                      const float radii[kSideCount][3], float clearance, int iterations,
                      float soft_start, const Vec3& forward, LegRepair* rep);

// The same with the leg to move given (0 or 1; -1 only measures).
float keep_leg_apart(const LegPose fk[kSideCount], int swing, const float radii[kSideCount][3],
                     float clearance, int iterations, float soft_start, const Vec3& forward,
                     LegRepair* rep);

// True when keep_legs_apart() would find no capsule of the swinging leg
// `swing` closer than `clearance` (m) to one of the other leg, so that it
// would leave `rep` as it is: the same answer, far cheaper in the usual case
// of legs well apart. The capsules are (hip, knee), (knee, ankle),
// (ankle, tip) of each leg as solved (fk[s].upper.translation, then
// rep.leg[s].knee, .ankle, .tip). It changes whenever keep_legs_apart()'s
// measure does. No allocation.
bool legs_clear(const LegPose fk[kSideCount], const LegRepair& rep,
                const float radii[kSideCount][3], int swing, float clearance);

}  // namespace gait
