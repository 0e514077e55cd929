// MotionAsset: the immutable, shareable result of a bake — one analysed
// cycle, the quality settings, and the quality samples of the parameter
// space. Any number of controllers on any number of threads share one asset
// (through std::shared_ptr<const MotionAsset>); nothing in it changes after
// creation.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "gait/core/status.h"
#include "gait/runtime/cycle.h"
#include "gait/runtime/quality.h"

namespace gait {

// One axis of the sampled parameter box.
struct ParamAxis {
  float min = 0.0f;
  float max = 0.0f;
  int count = 1;  // grid points (>= 1); a single point samples `min`
  float value(int i) const {
    return count <= 1 ? min : min + (max - min) * static_cast<float>(i) / (count - 1);
  }
};

// The parameter box of a bake: (turn, stride, facing, cadence).
struct ParamBox {
  ParamAxis turn{-kPi, kPi, 25};
  ParamAxis stride{0.0f, 1.5f, 16};
  ParamAxis facing{-kPi, kPi, 19};
  ParamAxis cadence{0.6f, 1.6f, 6};
  int refine_levels = 1;  // bisection passes near the valid boundary (0 = off)

  int grid_count() const {
    return turn.count * stride.count * facing.count * cadence.count;
  }
  // Samples [0, grid_count()) of an asset are the grid in this order
  // (cadence fastest); refinement samples, off the grid, follow them.
  int grid_index(int it, int is, int ifc, int ic) const {
    return ((it * stride.count + is) * facing.count + ifc) * cadence.count + ic;
  }
};

// The limits of a box, checked wherever one comes in (a bake, a C bake
// desc, MotionAsset::create and so an asset file). Fails with
//   kInvalidArgument  an axis without finite min <= max and 1..100000
//                     points, or a cadence that is not > 0;
//   kOutOfRange       refine_levels outside 0..8.
// (A bake also refuses a grid of more than 20 million points, which is
// work, not a malformed box: an asset may describe a larger box than it
// holds samples of.)
// The message names the field ("box.stride ...") and the values.
Status validate(const ParamBox& box);

// Per leg, what the runtime needs every tick (derived from the cycle).
struct LegGeometry {
  float upper_length = 0.0f;  // hip to knee (m)
  float lower_length = 0.0f;  // knee to ankle (m)
  float thigh_radius = 0.0f;  // capsule radii actually used (m)
  float shin_radius = 0.0f;
  float foot_radius = 0.0f;
  int tip = kNoJoint;         // toe joint or the foot's tip, for the foot capsule
  // {thigh, shin, foot} radii, as leg_capsules() (capsule.h) takes them.
  void radii(float out[3]) const {
    out[0] = thigh_radius;
    out[1] = shin_radius;
    out[2] = foot_radius;
  }
};

// Per foot, where its phases are (frames; circular).
struct FootTimeline {
  int stance_start = 0;      // first Landing frame
  int support_start = 0;     // first Supporting frame
  int depart_start = 0;      // first Departing frame
  int flight_start = 0;      // first Flying frame
};

class MotionAsset {
 public:
  // Validates the cycle and samples and derives the per-frame model-space
  // poses and the leg geometry. `backward_samples`, when given, are the
  // samples of the same box on the cycle played backward (reversed()):
  // the asset then holds that walk too, backward(), for walking backward.
  static Result<std::shared_ptr<const MotionAsset>> create(
      Cycle cycle, QualitySettings settings, ParamBox box,
      std::vector<QualitySample> samples, std::vector<QualitySample> backward_samples = {});

  const Cycle& cycle() const { return cycle_; }
  const QualitySettings& settings() const { return settings_; }
  const ParamBox& box() const { return box_; }
  std::span<const QualitySample> samples() const { return samples_; }
  // Root-space model transforms of frame i (joint_count of them).
  std::span<const Transform> model(int frame) const {
    return {model_.data() + static_cast<size_t>(frame) * cycle_.joint_count(),
            static_cast<size_t>(cycle_.joint_count())};
  }
  const LegGeometry& leg(Side s) const { return legs_[static_cast<int>(s)]; }
  const FootTimeline& timeline(Side s) const { return timelines_[static_cast<int>(s)]; }
  // Joints below each upper leg (inclusive), in topological order: what IK
  // changes and FK must refresh.
  std::span<const int> leg_chain(Side s) const { return leg_chains_[static_cast<int>(s)]; }
  // The spine: the joints from just above the hips up to the chest (the
  // first joint with two or more limbs below it, the arms and the neck),
  // found from the skeleton; empty for a skeleton with nothing above the
  // hips. The controller twists them to turn the chest (orientation
  // warping of the upper body).
  std::span<const int> spine() const { return spine_; }
  int chest() const { return spine_.empty() ? kNoJoint : spine_.back(); }
  // Every joint at or below the first spine joint, in topological order:
  // what FK refreshes after a twist.
  std::span<const int> upper_body() const { return upper_body_; }
  // The chest's forward direction in its own frame: the source cycle's
  // root-space forward (+Z) seen from the chest, averaged over the frames.
  Vec3 chest_forward() const { return chest_forward_; }
  int valid_sample_count() const { return valid_count_; }
  // The walk played backward (reversed(cycle())), with its own quality
  // samples over the same box, owned by this asset; null when the asset was
  // made without it (an asset file of version 2, or a bake told not to).
  const MotionAsset* backward() const { return backward_.get(); }
  // The backward walk's samples (empty without one).
  std::span<const QualitySample> backward_samples() const {
    return backward_ ? backward_->samples() : std::span<const QualitySample>();
  }
  // Bytes the asset holds: the object and every array it owns (the
  // skeleton's names included), by capacity.
  size_t memory_size() const;
  // The source cycle's largest per-frame turn (rad) of each leg segment
  // (0 thigh, 1 shin, 2 foot) in the root frame: the continuity reference.
  float source_segment_turn(Side s, int segment) const {
    return source_turn_[static_cast<int>(s)][segment];
  }
  // What the source cycle itself measures, the 1 of every quality term
  // (derived from the cycle and settings, not stored).
  const QualityReference& quality_reference() const { return reference_; }

  // Exposed for the bake, which needs the geometry before any sample exists.
  static Result<std::shared_ptr<const MotionAsset>> prepare(Cycle cycle,
                                                            QualitySettings settings);

 private:
  MotionAsset() = default;
  static constexpr size_t kMaxSpineJoints = 8;  // more is not a spine
  static void find_spine(MotionAsset* a);
  Cycle cycle_;
  QualitySettings settings_;
  ParamBox box_;
  std::vector<QualitySample> samples_;
  std::vector<Transform> model_;
  LegGeometry legs_[kSideCount];
  FootTimeline timelines_[kSideCount];
  std::vector<int> leg_chains_[kSideCount];
  std::vector<int> spine_;
  std::vector<int> upper_body_;
  Vec3 chest_forward_{0.0f, 0.0f, 1.0f};
  int valid_count_ = 0;
  std::shared_ptr<const MotionAsset> backward_;
  float source_turn_[kSideCount][3] = {};
  QualityReference reference_;
};

}  // namespace gait
