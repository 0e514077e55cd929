// Two-bone analytic IK for a leg (hip -> knee -> ankle), as a runtime job.
//
// The job reads the posed positions of the three joints, a target for the
// ankle and a pole (a point the knee should face), and writes two rotation
// deltas. It works in whatever space the caller gives (model or world), as
// long as all inputs are in the same one. Run() is allocation-free on success,
// has no virtual calls and uses no trigonometry (one exp() for soft IK).
//
// Typical use, once per leg and tick:
//
//   Quat start_fix, mid_fix;
//   float residual;
//   TwoBoneIkJob ik;
//   ik.start = pose.model[leg.upper];
//   ik.mid = pose.model[leg.lower];
//   ik.end = pose.model[leg.foot];
//   ik.target = foot_goal;
//   ik.pole = pose.model[leg.lower].translation + 0.3f * knee_forward;
//   ik.start_correction = &start_fix;
//   ik.mid_correction = &mid_fix;
//   ik.residual = &residual;
//   GAIT_RETURN_IF_ERROR(ik.run());
//   const TwoBoneIkRotations r = two_bone_ik_rotations(
//       start_fix, mid_fix, pose.model[hips].rotation,
//       ik.start.rotation, ik.start.rotation /* mid's parent */,
//       ik.mid.rotation);
//   pose.local[leg.upper].rotation = r.start_local;
//   pose.local[leg.lower].rotation = r.mid_local;
//   // Keep the foot's model rotation (e.g. the locked one):
//   pose.local[leg.foot].rotation = local_rotation_for_model(r.mid_model,
//   foot_goal_rotation);
#pragma once

#include "gait/core/math.h"
#include "gait/core/status.h"

namespace gait {

// Bones shorter than this (m) are rejected as zero-length.
inline constexpr float kTwoBoneIkMinBoneLength = 1e-5f;

// The pole stops deciding the bend plane when it comes within this angle of
// the hip->target line; it is given as the sine of the angle (~11.5 degrees,
// i.e. 11 cm off the line for a pole 0.57 m from the hip). Inside the band
// the bend plane blends smoothly (smoothstep) to the previous one, so the
// knee never spins with the pole's plane as the target passes the pole.
inline constexpr float kTwoBoneIkPoleFadeSin = 0.2f;

struct TwoBoneIkJob {
  // ---- Inputs -------------------------------------------------------------
  // Current transforms of the three joints, all in the same space (model or
  // world). run() reads the translations only; the rotations are checked for
  // finiteness and are there for two_bone_ik_rotations(). Scale is ignored.
  // Bone lengths are |mid - start| (upper) and |end - mid| (lower); both must
  // be at least kTwoBoneIkMinBoneLength.
  Transform start;  // hip joint (upper leg)
  Transform mid;    // knee joint (lower leg)
  Transform end;    // ankle joint (foot)
  // Where `end` must go (m, same space).
  Vec3 target{0.0f};
  // A point the knee should face (m, same space): the animated knee position
  // plus its forward direction times an offset (e.g. 0.3 m). The knee ends in
  // the plane (start, target, pole). The pole picks the plane; the side of the
  // target line the knee goes to is the side the leg is already bent toward,
  // so a pole that passes behind the target line as the target moves (a leg
  // swung far forward) cannot reverse the knee. With a pole that follows the
  // knee the two agree and the knee is on the pole's side. The pole's plane
  // is followed exactly while it is within 60 degrees of the previous bend
  // plane and the pole is more than kTwoBoneIkPoleFadeSin off the target
  // line; outside that it blends smoothly toward the previous bend plane, so
  // the knee moves continuously as the target moves.
  Vec3 pole{0.0f, 0.0f, 1.0f};
  // Fraction of the full reach (upper + lower) where soft IK begins, in
  // [0, 1]; 1 turns softening off. Beyond soft_start * reach the distance
  // the leg extends to approaches the full reach exponentially:
  //   d' = ds + (L - ds) * (1 - exp(-(d - ds) / (L - ds))),  ds = soft_start*L
  // so the knee never snaps straight; the price is that targets beyond ds
  // are missed by a little (see residual).
  float soft_start = 0.97f;
  // Blend of the correction in [0, 1]: 0 leaves the pose as it is (both
  // corrections exactly identity), 1 applies the full solve. Each correction
  // is nlerp'ed from identity.
  float weight = 1.0f;

  // ---- Outputs (caller-owned) ---------------------------------------------
  // Required. Rotation delta (same space as the inputs) to pre-multiply onto
  // start's rotation:  start'.rotation = start_correction * start.rotation.
  // It swings the thigh and twists it so the knee's hinge stays its hinge.
  Quat* start_correction = nullptr;
  // Required. Rotation delta for mid, applied after start's (which mid
  // inherits as start's child):
  //   mid'.rotation = mid_correction * start_correction * mid.rotation.
  // It is a pure rotation about the knee's hinge (the bend plane normal).
  Quat* mid_correction = nullptr;
  // Optional. Distance (m) from the achieved end position (the input pose
  // with both corrections applied, weight included) to target. Zero (to
  // float precision) for a target inside soft_start * reach at weight 1;
  // soft IK and unreachable targets show here.
  float* residual = nullptr;
  // Optional. True when the target is within reach:
  //   |upper - lower| <= |target - start| <= upper + lower.
  // (Soft IK may still leave a small residual for a reachable target.)
  bool* reached = nullptr;

  // Failure cases, all checked before anything is written:
  //  - kInvalidArgument: start_correction or mid_correction is null;
  //    a translation or rotation of start/mid/end, target, pole, soft_start
  //    or weight is not finite; the upper (start->mid) or lower (mid->end)
  //    bone is shorter than kTwoBoneIkMinBoneLength.
  //  - kOutOfRange: soft_start or weight outside [0, 1].
  // Degenerate but valid inputs (documented, never NaN):
  //  - target at the hip (closer than 1e-6 * reach): the leg keeps pointing
  //    where its ankle points now; the leg folds as far as it can.
  //  - target closer than |upper - lower|: the leg folds fully, pointing at
  //    the target; reached = false.
  //  - pole on (or within kTwoBoneIkPoleFadeSin of) the hip->target line, or
  //    at the hip: the previous bend plane is kept, i.e. the plane of the
  //    posed hip, knee and ankle, turned the least needed to contain the
  //    target (blended smoothly with the pole's plane inside the band).
  //  - straight posed knee: its hinge is unknown from positions, so the plane
  //    through hip, ankle and pole stands in for the bend plane, and the knee
  //    bends about the normal of the new bend plane.
  //  - a pole that contradicts a clearly bent knee (the pole's plane more than
  //    90 degrees from the posed bend plane): the better-conditioned of the
  //    two decides the side; the answer may switch between them there.
  Status validate() const;
  // validate(), then solve. On failure the outputs are left untouched.
  // No allocation on success (a failed Status carries a heap message).
  Status run() const;
};

// New rotations of the two bones after IK.
struct TwoBoneIkRotations {
  Quat start_local;  // write into Pose::local[start]
  Quat mid_local;    // write into Pose::local[mid]
  Quat start_model;  // start's new model rotation
  Quat mid_model;    // mid's new model rotation (the foot's parent, usually)
};

// Turns the job's corrections into local rotations. Inputs are the rotations
// as posed before IK, in the space the job ran in:
//  - start_parent_model: model rotation of start's parent (e.g. the hips);
//  - start_model, mid_model: model rotations of start and mid;
//  - mid_parent_model: model rotation of mid's parent, which is start_model
//    for a plain leg; pass the in-between joint's rotation when the rig has
//    one (e.g. a thigh twist joint), whose own local rotation is unchanged.
// All quaternions must be unit; results are normalized.
TwoBoneIkRotations two_bone_ik_rotations(const Quat& start_correction,
                                         const Quat& mid_correction,
                                         const Quat& start_parent_model,
                                         const Quat& start_model,
                                         const Quat& mid_parent_model,
                                         const Quat& mid_model);

// The local rotation that gives a joint the model rotation `desired_model`
// under a parent with model rotation `parent_model` (both unit):
// conjugate(parent_model) * desired_model. Used to keep the foot's
// orientation after IK: pass TwoBoneIkRotations::mid_model as the parent.
Quat local_rotation_for_model(const Quat& parent_model,
                              const Quat& desired_model);

// Applies the corrections to model-space (or world-space) transforms in place,
// for callers that skip a full FK pass (e.g. the quality bake): rotations of
// all three, positions of mid and end. `end` turns with the shin; set its
// rotation afterwards if the foot keeps its own orientation. Joints below
// `end` are not touched.
void apply_two_bone_ik(const Quat& start_correction, const Quat& mid_correction,
                       Transform& start, Transform& mid, Transform& end);

}  // namespace gait
