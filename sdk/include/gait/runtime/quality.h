// Quality of one deformation (docs/quality-space.md): what a parameter vector p
// does to the cycle (its outcome), whether the repaired motion still looks
// right (the discard rules: IK error, continuity, leg collision) and how far
// it is from failing (the graded terms reach, continuity, clearance, timing,
// whose minimum is the sample's quality).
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
  // Timing: the timing term is 0 where a leg segment's mean angular speed,
  // or the swing foot's mean speed, is this many times the source's, faster
  // (the legs whip) or slower (they crawl); > 1. It discards nothing.
  float max_timing_ratio = 2.0f;
};

// The graded terms of a sample (docs/quality-space.md), each in [0, 1]: 1
// where the repaired motion is as good as the source cycle's own (measured by
// the same simulation at p = (0, 1, 0, 1)), falling to 0 at the edge where
// the sample fails as 1 - w^5 of the share w of the way from the source's
// measure to that edge: 0.99 at 40 % of the way, 0.9 at 63 %, 0.5 at 87 %.
// Computed for discarded samples too.
struct QualityTerms {
  // The IK margin: the smallest distance of a leg from full extension toward
  // its goal (QualitySample::ik_margin) against the source's, and the IK
  // error and planted drift against their discard thresholds (the lowest of
  // the three). The margin's part is 0 at 2 % of the leg length below the
  // source's margin, or at full extension if the source's margin is larger;
  // the others at the IK discard.
  float reach = 0.0f;
  // The largest per-frame excess turn of a leg segment (joint_jump) against
  // the source's, 0 at max_joint_jump (the continuity discard).
  float continuity = 0.0f;
  // The smallest distance between the left and right leg capsules
  // (min_separation) against the source's, 0 at -collision_tolerance (the
  // collision discard).
  float clearance = 0.0f;
  // The share w is |ln r| / ln(max_timing_ratio) for the speed ratio r
  // farthest from 1 of joint_speed_ratio and swing_speed_ratio. Cadence
  // scales every speed, so this is the term cadence changes.
  float timing = 0.0f;

  // The lowest term: the sample's quality when it is valid.
  float lowest() const;
};

// The terms in a fixed order, for reports and maps.
enum class QualityTerm : uint8_t { kReach = 0, kContinuity = 1, kClearance = 2, kTiming = 3 };
inline constexpr int kQualityTermCount = 4;
const char* quality_term_name(QualityTerm term);  // "reach", "continuity", ...
float term_value(const QualityTerms& terms, QualityTerm term);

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
  float quality = 0.0f;   // [0, 1]: terms.lowest(); 0 if discarded
  DiscardReason reason = DiscardReason::kNone;
  float ik_error = 0.0f;       // metres summed over frames and legs (residuals under 0.1 mm, the solver's round-off, count as 0)
  float planted_drift = 0.0f;  // largest Supporting drift (m)
  float joint_jump = 0.0f;     // largest per-frame excess turn of a leg joint (rad)
  float min_separation = 0.0f; // closest left/right capsule distance (m; < 0 penetrates)
  QualityTerms terms;
  // Smallest over frames and legs of (leg length - distance from the hip,
  // as lowered by the pelvis drop, to the ankle goal) (m; < 0: out of reach).
  float ik_margin = 0.0f;
  // Mean angular speed of each leg segment (thigh, shin, foot; rad/s, in the
  // root frame, at the sample's cadence) over the source's: the ratio
  // farthest from 1 (in log) of the six.
  float joint_speed_ratio = 1.0f;
  // Mean world speed of each ankle while Flying over the source's: the
  // ratio farthest from 1 of the two.
  float swing_speed_ratio = 1.0f;

  bool valid() const { return reason == DiscardReason::kNone; }
};

// What the source cycle itself measures: evaluate_quality()'s simulation at
// p = (0, 1, 0, 1), where every term is 1 by definition. MotionAsset
// derives it from the cycle and settings (it is not stored in the file).
struct QualityReference {
  bool measured = false;      // false when that simulation failed: absolute edges are used
  float leg_length = 0.0f;    // m, the shorter leg's upper + lower length
  float ik_margin = 0.0f;     // m
  float ik_error = 0.0f;      // m
  float planted_drift = 0.0f; // m
  float joint_jump = 0.0f;    // rad
  float min_separation = 0.0f;          // m
  float segment_speed[kSideCount][3] = {};  // mean rad/s of thigh, shin, foot at cadence 1
  float swing_speed[kSideCount] = {};       // mean m/s of the Flying ankle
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
  Vec3 goal[kSideCount];         // the ankle goal the IK was given
  float residual[kSideCount];    // IK miss of the ankle goal (m)
  Quat root_rotation;            // yaw of the deformed root frame
  float pelvis_drop = 0.0f;      // how far the body was lowered (m)
};

// Optional record of a simulation, for tests and pictures.
struct QualityTrace {
  std::vector<LegFrame> frames;  // 2N frames: two chained cycles
};

// Simulates p held constant over two chained cycles (plus the cycle before,
// so the locks of feet already planted at the start are known), measures
// IK error, continuity and collision, and grades the terms against the
// asset's QualityReference. `asset` needs only its cycle and settings
// (MotionAsset::prepare). Thread-safe; allocation-free after the first call
// on a thread unless `trace` is given.
QualitySample evaluate_quality(const MotionAsset& asset, const DeformParams& p,
                               QualityTrace* trace = nullptr);

// Continuity of a trace: the largest per-frame turn of a corrected leg
// segment (thigh, shin, foot, in the root frame) beyond the source cycle's
// own largest per-frame turn of that segment (rad; <= 0 when smoother).
float continuity_excess(const MotionAsset& asset, const QualityTrace& trace);

}  // namespace gait
