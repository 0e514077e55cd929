// The graded terms of a quality sample (quality.h, QualityTerms): the
// measures evaluate_quality() takes from the frames it simulated, the
// source's own (QualityReference) and the grading of one against the other.
#pragma once

#include <span>

#include "gait/runtime/motion_asset.h"
#include "gait/runtime/quality.h"

namespace gait {

// Speeds and margins of the 2N measured frames of one simulation.
struct FrameMeasures {
  float ik_margin = 0.0f;                   // m, smallest over frames and legs
  float segment_speed[kSideCount][3] = {};  // mean rad/s of thigh, shin, foot (root frame)
  float swing_speed[kSideCount] = {};       // mean m/s of the Flying ankle (world)
};

// `frames` are consecutive simulation frames (cycle frames) played at
// `cadence`.
FrameMeasures measure_frames(const MotionAsset& asset, std::span<const LegFrame> frames,
                             float cadence);

// Fills q->ik_margin, the speed ratios, q->terms and q->quality from the
// discard measures already in q (ik_error, planted_drift, joint_jump,
// min_separation, reason) and `m`. The term of q's discard reason is 0.
void grade_sample(const QualityReference& ref, const QualitySettings& settings,
                  const FrameMeasures& m, QualitySample* q);

// The terms of a sample that could not be simulated (non-finite or negative
// parameters, a failed repair): every one 0.
void grade_failed(QualitySample* q);

// The source's own measures (see QualityReference), from evaluate_quality()
// at p = (0, 1, 0, 1) on `asset`, whose cycle, legs and timelines must be
// ready.
QualityReference measure_reference(const MotionAsset& asset);

}  // namespace gait
