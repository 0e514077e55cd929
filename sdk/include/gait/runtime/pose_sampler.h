// Pose sampling: the cycle sampled at a fractional frame and carried through
// forward kinematics into local and model-space joint transforms, and the
// write-back of a foot repair's solved leg rotations into that pose. The
// controller runs one PoseSamplingJob and one LegWriteJob per tick around
// the foot repair (leg_solver.h).
//
// Modelled on ozz-animation's SamplingJob: what depends only on the asset is
// worked out once (PoseLayout, immutable, shareable by any number of
// characters and threads); each job is a plain struct of inputs and
// caller-owned outputs with validate() and run(). run() validates first and
// writes nothing on failure; it does not allocate, and on x86-64 it works on
// four floats at a time (SSE2) with results bit-identical to the scalar GLM
// code (built with GAIT_NO_SIMD).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <span>
#include <vector>

#include "gait/core/math.h"
#include "gait/core/status.h"
#include "gait/runtime/leg_solver.h"

namespace gait {

class MotionAsset;

// What the sampler knows of an asset's cycle: which joints ever move, and
// whether every local scale is exactly 1 (then the scale terms are skipped,
// which changes no bit of the result: 1 * x == x, 1 + 0 * t == 1).
class PoseLayout {
 public:
  // Its one array comes from `memory`.
  explicit PoseLayout(const MotionAsset& asset,
                      std::pmr::memory_resource* memory = std::pmr::get_default_resource());

  int joint_count() const { return static_cast<int>(animated_.size()); }
  // Every local scale of the cycle is exactly 1.
  bool unit_scale() const { return unit_scale_; }
  // The two leg chains hold no joint of each other nor each other's parent,
  // so LegWriteJob may refresh them side by side.
  bool legs_independent() const { return legs_independent_; }
  // 0 = the joint's local transform is the same, bit for bit, in every
  // frame (never a root, which the pelvis drop lowers, a solved leg joint,
  // which IK rewrites, nor a spine joint, which the upper body's twist
  // rewrites).
  bool animated(int joint) const { return animated_[static_cast<size_t>(joint)] != 0; }
  std::span<const uint8_t> animated_flags() const { return animated_; }  // per joint, 0 or 1

  // Writes the locals of the joints that never move into `local`
  // (joint_count() entries); PoseSamplingJob leaves them as they are, so
  // this is done once per pose buffer. Other entries are not touched.
  void fill_constant_locals(const MotionAsset& asset, std::span<Transform> local) const;

 private:
  std::pmr::vector<uint8_t> animated_;
  bool unit_scale_ = false;
  bool legs_independent_ = false;
};

// Floats of scratch the jobs need for `joints` joints: per joint the model
// translation and rotation (8 floats), then the local ones (8 floats).
inline size_t pose_scratch_floats(int joints) { return 16 * static_cast<size_t>(joints); }

// Samples the cycle at `frame` (linear between frames, nlerp for rotations)
// and runs FK. Parents come before their children in the skeleton.
struct PoseSamplingJob {
  // ---- Inputs -------------------------------------------------------------
  const MotionAsset* asset = nullptr;
  const PoseLayout* layout = nullptr;  // made from `asset`
  float frame = 0.0f;                  // cycle frame in [0, N)
  // ---- Outputs (caller-owned) ---------------------------------------------
  // joint_count() entries each. `local` holds the constant joints' locals
  // (PoseLayout::fill_constant_locals); `model` is relative to the root
  // frame of the cycle (root space).
  std::span<Transform> local;
  std::span<Transform> model;
  // At least pose_scratch_floats(joint_count()); what it holds afterwards is
  // LegWriteJob's input.
  std::span<float> scratch;

  // Failure cases (kInvalidArgument), checked before anything is written:
  // a null asset or layout; a layout of another joint count; a span shorter
  // than needed; `frame` not finite or outside [0, N).
  Status validate() const;
  Status run() const;
};

// Lowers the body by a pelvis drop and writes solved leg rotations into a
// sampled pose: each solved joint (upper, lower, foot) gets the model
// rotation of its LegSolve, as a local relative to its parent, and the leg
// chains' model transforms are refreshed.
struct LegWriteJob {
  // ---- Inputs -------------------------------------------------------------
  const MotionAsset* asset = nullptr;
  const PoseLayout* layout = nullptr;
  std::span<const LegSolve> legs;  // kSideCount, in Side order; model space
  float pelvis_drop = 0.0f;        // m the whole body comes down (>= 0)
  // ---- In and out (caller-owned) -------------------------------------------
  // The pose and scratch a PoseSamplingJob just wrote.
  std::span<Transform> local;
  std::span<Transform> model;
  std::span<float> scratch;

  // Failure cases (kInvalidArgument), checked before anything is written:
  // a null asset or layout; a layout of another joint count; fewer than
  // kSideCount legs; a span shorter than needed; a pelvis drop that is
  // negative or not finite.
  Status validate() const;
  Status run() const;
};

}  // namespace gait
