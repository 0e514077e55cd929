// Foot repair per phase (docs/concepts.md, "Foot repair"), shared by the quality bake and
// the run-time controller so both judge and play the same motion:
// Flying = the deformed FK foot; Landing = blend from FK to the lock;
// Supporting = the lock, fixed in world space; Departing = the toe kept
// where it was planted until the animation lifts it, then back to FK. Then
// two-bone IK puts the ankle on the goal with the foot's orientation kept.
// Allocation-free.
#pragma once

#include "gait/core/math.h"
#include "gait/core/status.h"
#include "gait/runtime/capsule.h"
#include "gait/runtime/cycle.h"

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

// Where foot `s` is in its phase at cycle phase u (frames, any real value):
// the phase, and the progress through it in [0, 1).
struct PhaseState {
  FootPhase phase = FootPhase::kFlying;
  float progress = 0.0f;
  float frames_to_support = 0.0f;  // Landing: frames until Supporting starts
  // The cycle plays a walk backward (Cycle::backward): Landing puts the toe
  // down first and Departing lifts the foot from its heel.
  bool backward = false;
};
PhaseState phase_state(const MotionAsset& asset, Side s, float u);

// A planted foot: where the ankle is locked in the world, with the foot's
// root-space rotation at the moment of locking (to replay the heel rise).
struct FootLock {
  Vec3 position{0.0f};
  Quat rotation{1.0f, 0.0f, 0.0f, 0.0f};         // world
  Quat source_rotation{1.0f, 0.0f, 0.0f, 0.0f};  // root space, at lock time
};

// The goal of the ankle for a phase. `fk` is the deformed FK foot and
// `fk_source_rotation` its root-space rotation now; `lock` is the planted foot
// (the predicted one during Landing); `tip_local` is the toe in the foot's
// frame (zero without a toe: the ankle then plays the toe's part). `fk` and
// `lock` share one space with +Y up (world, or the root space at the same
// instant). Flying = FK; Supporting = the lock; Landing holds the ankle
// over the lock horizontally while its height and orientation blend from FK
// into the lock's (the heel settles where the foot will plant instead of
// sliding there: the swing has aimed it there, FootGoalInput::landing_offset).
// Departing keeps the toe planted where the lock put it (horizontally;
// its height follows the animation) while the foot turns about it with the
// animation's heel rise, and releases it into FK as the animation lifts the
// toe (from 1 cm above the locked toe's height to 4 cm), in any case over
// the last 30 % of Departing; the goal is exactly FK when Flying starts.
// With hold_to_lift (the controller's rule) the toe is not released within
// Departing at all: it rises where it was planted, the foot turning into
// the animation's orientation, and the caller carries what is left into
// the air (FootGoalInput::air_offset).
// Walking backward (PhaseState::backward) the contacts are the same ones
// played in reverse: Landing holds the toe over the lock's toe horizontally
// while the foot rolls down about it with the animation (its rotation
// against the lock's, replayed on the lock, blended in from FK), and
// Departing holds the ankle over the lock horizontally while its height and
// orientation blend from the lock's into FK, as the heel is the last to
// leave; what is left when Flying starts is the caller's to release in the
// air. hold_to_lift has no part in them.
// Blends use smoothstep, so the goal is continuous in position and velocity
// at every phase boundary (for an FK foot that is itself smooth).
FootTarget foot_target(const PhaseState& phase, const FootTarget& fk,
                       const Quat& fk_source_rotation, const FootLock& lock,
                       const Vec3& tip_local, bool hold_to_lift = false);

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

// Everything one foot's goal depends on at one instant.
struct FootGoalInput {
  PhaseState phase;
  FootLock lock;               // the planted (or, Landing, predicted) foot
  Quat fk_source_rotation;     // the foot's root-space rotation in the cycle now
  Vec3 tip_local{0.0f};        // toe in the foot's frame
  // Departing: the toe is held until the animation lifts it, and whatever
  // is left at the end of the phase is the caller's to release in the air
  // (air_offset); false (the bake's): the release is forced over the end of
  // Departing, so a lifting foot is back on its animation.
  bool hold_to_lift = false;
  // A Flying foot's goal is its FK pose moved by this offset (in the pose's
  // space): what is left of the repair it had on the ground.
  Vec3 air_offset{0.0f};
  // ... and by this one, blended in over the swing (landing_aim()): where
  // the coming Landing holds the ankle (over its lock, the FK ankle where
  // Supporting starts) against where the FK ankle is when Landing starts,
  // horizontal, in the pose's space. The foot then comes down where it
  // plants.
  Vec3 landing_offset{0.0f};
};

// How much of FootGoalInput::landing_offset a Flying foot at `progress`
// (0..1) carries: none over the first kAimFrom of the swing (the foot is
// still lifting), all of it from kAimTo on (before it comes down), a
// smoothstep between.
float landing_aim(float progress);

// How far (t in (0, 1], to 2^-12) a goal slides from where it is held
// toward the animated foot before ok(t) holds: the smallest such t for an ok
// that, once it holds, holds for every larger t (1 when none). What a held
// or carried foot gives way by, in repair_legs() to stay in reach and in the
// controller to keep the legs apart.
template <class Ok>
float give_way(Ok&& ok) {
  float lo = 0.0f, hi = 1.0f;
  for (int i = 0; i < 12; ++i) {
    const float mid = 0.5f * (lo + hi);
    (ok(mid) ? hi : lo) = mid;
  }
  return hi;
}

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
// against a planted (Supporting, Departing) one; with both in the air (a
// clip with a flight phase) the one further into its swing, which aims at
// its landing (landing_aim()) while the other has just lifted; -1 when
// both feet are alike on the ground (both planted, both Landing), where it
// only measures.
int leg_to_move(const FootGoalInput in[kSideCount]);

// Run-time clearance between the legs (the controller's, after
// repair_legs): the quality space was measured with the parameters held, and
// a change of parameters mid-step can bring the swinging leg into the
// planted one. The leg that moves is the Flying one, else a Landing one
// against a planted (Supporting, Departing) one; when a capsule of it comes
// within `clearance` (m) of a capsule of the other leg, its foot goal is
// pushed sideways (horizontally, away from the other leg) by the shortfall
// and the leg solved again, up to `iterations` times. The push grows
// continuously from zero as the gap closes (a soft barrier), so it adds no
// pop. Returns the smallest separation left (m; < 0 still penetrating).
// radii[s] = {thigh, shin, foot}. No allocation.
float keep_legs_apart(const LegPose fk[kSideCount], const FootGoalInput in[kSideCount],
                      const float radii[kSideCount][3], float clearance, int iterations,
                      float soft_start, const Vec3& forward, LegRepair* rep);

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
