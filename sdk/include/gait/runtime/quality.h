// Quality of one deformation (docs/quality-space.md): what a parameter vector p
// does to the cycle (its outcome) and whether the repaired motion still
// looks right (IK error, continuity, leg collision).
#pragma once

#include <cstdint>

#include <vector>

#include "gait/runtime/deformation.h"

namespace gait {

enum class DiscardReason : uint8_t {
  kNone = 0,        // valid
  kIk = 1,          // feet out of reach (or drifting) past the threshold
  kContinuity = 2,  // a corrected leg joint jumps past the threshold
  kCollision = 3,   // left and right leg capsules interpenetrate
};
inline constexpr int kDiscardReasonCount = 4;
const char* discard_reason_name(DiscardReason reason);  // "none", "ik", ...

// Thresholds of the quality measure; stored in the asset with its samples.
struct QualitySettings {
  // IK: sample discarded when the summed error over the two simulated
  // cycles exceeds this (metres summed over frames and legs).
  float max_ik_error = 0.05f;
  // IK: sample discarded when a Supporting foot drifts more than this (m)
  // from its lock (soft IK or out of reach).
  float max_planted_drift = 0.001f;
  // Soft IK begins at this fraction of the leg's reach (never below the
  // source's own extension at that frame, so the source is reproduced).
  float soft_ik_start = 0.97f;
  // Continuity: a corrected leg joint may turn per frame by at most this
  // much more than the source's own largest per-frame turn (rad).
  float max_joint_jump = 0.26f;  // ~15 degrees
  // Capsule radii as fractions of the leg length (thigh, shin, foot). They
  // are shrunk, if needed, so that the source cycle itself does not collide.
  float thigh_radius = 0.075f;
  float shin_radius = 0.05f;
  float foot_radius = 0.04f;
  // Allowed penetration (m) before a sample is discarded for collision.
  float collision_tolerance = 0.0f;
  // Largest pelvis drop when a locked foot is out of reach, as a fraction of
  // the leg length (0.03 * 0.9 m = 2.7 cm); 0 = off.
  float max_pelvis_drop = 0.03f;
};

// Outcome: what the deformation does to the character (world-independent).
struct Outcome {
  float speed_along = 0.0f;   // m/s along the facing direction
  float speed_across = 0.0f;  // m/s to the character's left
  float turn_rate = 0.0f;     // rad/s of the path
  float facing_offset = 0.0f; // rad, body yaw relative to the path
};

struct QualitySample {
  DeformParams params;
  Outcome outcome;
  float quality = 0.0f;   // [0, 1]: 1 / (1 + ik_error / max_ik_error); 0 if discarded
  DiscardReason reason = DiscardReason::kNone;
  float ik_error = 0.0f;       // metres summed over frames and legs (residuals under 0.1 mm, the solver's round-off, count as 0)
  float planted_drift = 0.0f;  // largest Supporting drift (m)
  float joint_jump = 0.0f;     // largest per-frame excess turn of a leg joint (rad)
  float min_separation = 0.0f; // closest left/right capsule distance (m; < 0 penetrates)

  bool valid() const { return reason == DiscardReason::kNone; }
};

// The outcome of p for a cycle without simulating the feet.
Outcome outcome_of(const Cycle& cycle, const DeformParams& p);

class MotionAsset;

// One simulated frame of both legs after repair (world space).
struct LegFrame {
  Vec3 hip[kSideCount];
  Vec3 knee[kSideCount];
  Vec3 ankle[kSideCount];
  Vec3 tip[kSideCount];
  Vec3 lock[kSideCount];         // the lock position (meaningful when planted)
  FootPhase phase[kSideCount];
  float residual[kSideCount];    // IK miss of the ankle goal (m)
  Quat root_rotation;            // yaw of the deformed root frame
  float pelvis_drop = 0.0f;      // how far the body was lowered (m)
};

// Optional record of a simulation, for tests and pictures.
struct QualityTrace {
  std::vector<LegFrame> frames;  // 2N frames: two chained cycles
};

// Simulates p held constant over two chained cycles (plus the cycle before,
// so the locks of feet already planted at the start are known) and measures
// IK error, continuity and collision. `asset` needs only its cycle and
// settings (MotionAsset::prepare). Thread-safe; allocation-free after the
// first call on a thread unless `trace` is given.
QualitySample evaluate_quality(const MotionAsset& asset, const DeformParams& p,
                               QualityTrace* trace = nullptr);

// Continuity of a trace: the largest per-frame turn of a corrected leg
// segment (thigh, shin, foot, in the root frame) beyond the source cycle's
// own largest per-frame turn of that segment (rad; <= 0 when smoother).
float continuity_excess(const MotionAsset& asset, const QualityTrace& trace);

}  // namespace gait
