// The valid envelope: what a character can really walk, asked of the quality
// samples. Answers come from the samples that qualify (valid, with quality
// >= a minimum: the ones a ParamIndex holds and controllers use), walking
// with the body facing the path ("facing ~0": |facing offset| <= the facing
// tolerance). A sample's speed is its ground speed (m/s) and its turn rate
// the path's (rad/s; + = left).
//
// The tolerances are half a grid step at the box's fastest cadence, so every
// value between grid samples has a sample in reach:
//   turn_rate = 0.5 * turn step * cadence.max / cycle seconds
//   speed     = 0.5 * stride step * cadence.max * neutral speed
//   facing    = min(0.5 * facing step, 0.25 rad)
//   motion    = half the diagonal of one grid cell in ParamIndex key units
// (each at least 1e-3). This is the one definition of a speed range: the
// bake's coverage reports its straight-walk speed range through it too.
//
// Everything here is const, thread-safe and allocation-free (but the
// messages of errors).
#pragma once

#include <memory>
#include <span>

#include "gait/core/status.h"
#include "gait/runtime/motion_asset.h"
#include "gait/runtime/param_index.h"

namespace gait {

struct EnvelopeTolerances {
  float turn_rate = 1e-3f;  // rad/s
  float speed = 1e-3f;      // m/s
  float facing = 1e-3f;     // rad
  float motion = 1e-3f;     // ParamIndex key units (check_motion)
};

// The tolerances of a box for a cycle of `cycle_seconds` (at cadence 1)
// walking at `neutral_speed` (m/s), with the key units of `units`.
EnvelopeTolerances envelope_tolerances(const ParamBox& box, float cycle_seconds,
                                       float neutral_speed, const ParamIndexOptions& units);

struct MotionRange {
  float min = 0.0f;
  float max = 0.0f;
  int sample_count = 0;  // samples the range was taken from (0 = none: min = max = 0)
};

// The ground speeds of the qualifying samples that walk facing the path and
// turn at `turn_rate` (within the turn-rate tolerance).
MotionRange speed_range(std::span<const QualitySample> samples, float min_quality,
                        const EnvelopeTolerances& tolerances, float turn_rate);
// The turn rates of the qualifying samples that walk facing the path at
// ground speed `speed` (within the speed tolerance).
MotionRange turn_rate_range(std::span<const QualitySample> samples, float min_quality,
                            const EnvelopeTolerances& tolerances, float speed);

// The answer of Envelope::check_motion().
struct MotionCheck {
  bool valid = false;       // distance <= the motion tolerance
  float distance = 0.0f;    // key distance to the nearest qualifying sample
  int sample = -1;          // that sample
  float quality = 0.0f;     // its quality
  float speed = 0.0f;       // its motion: the closest walkable one (m/s,
  float turn_rate = 0.0f;   //   rad/s,
  float facing = 0.0f;      //   rad, wrapped to [-pi, pi])
};

// The envelope of a ParamIndex: its samples, its minimum quality and its
// key units, the tolerances of its asset's box.
class Envelope {
 public:
  explicit Envelope(std::shared_ptr<const ParamIndex> index);

  const EnvelopeTolerances& tolerances() const { return tolerances_; }
  const ParamIndex& index() const { return *index_; }

  // Errors: kInvalidArgument for a non-finite turn rate (or a speed that is
  // negative or not finite); kNotFound when no sample qualifies (it cannot
  // turn that fast, or walk at that speed).
  Result<MotionRange> speed_range(float turn_rate) const;
  Result<MotionRange> turn_rate_range(float speed) const;
  // The nearest qualifying sample to walking at `speed` (m/s, >= 0) turning
  // at `turn_rate` (rad/s) with the body `facing` (rad) off the travel
  // (outcome_of()), and whether it lies within the motion tolerance.
  // Errors: kInvalidArgument for non-finite values or a negative speed.
  Result<MotionCheck> check_motion(float speed, float turn_rate, float facing) const;

 private:
  std::shared_ptr<const ParamIndex> index_;
  EnvelopeTolerances tolerances_;
};

}  // namespace gait
