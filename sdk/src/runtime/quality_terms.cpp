#include "quality_terms.h"

#include <algorithm>
#include <cmath>

namespace gait {
namespace {

// The reach term's margin part falls to 0 over at least this fraction of the
// leg length below the source's own margin (a source whose leg nearly
// straightens somewhere would otherwise make every millimetre count as the
// whole margin).
constexpr float kMarginFloor = 0.02f;

// The IK error, drift and continuity terms are 1 at the source's own
// measure, unless the source itself lies in the last quarter of the way to
// the discard edge: then at 3/4 of the way (the source scores below 1
// there, which says it is near failing). The margin and clearance terms are
// 1 at the source's own measure.
constexpr float kReferenceShare = 0.75f;

// The shape of every term: 1 - w^5, where w is the share of the way from
// the source's measure (w = 0) to the discard edge (w = 1). Flat at the
// source, where a small departure from the best the clip does is not seen,
// and steep near the edge: a term is 0.99 at 40 % of the way, 0.9 at 63 %,
// 0.5 at 87 %. (A linear term, 1 - w, scored 90 % of the valid samples
// below 0.5, since most of the valid region lies near some edge, and left a
// threshold of 0.9 only the few samples next to the source.)
constexpr float kTermExponent = 5.0f;

float shaped(float linear) {
  const float w = 1.0f - std::clamp(linear, 0.0f, 1.0f);
  return 1.0f - std::pow(w, kTermExponent);
}

// 1 at `ref`, 0 at `edge`, linear between and clamped beyond: the share of
// the way left (1 - w of shaped()). `ref` must lie on the good side of
// `edge`.
float falling(float x, float ref, float edge) {
  const float span = ref - edge;
  if (!std::isfinite(x)) return 0.0f;
  // A threshold of 0 where the source measures 0 (no IK error, drift or
  // joint jump allowed): the source scores 1, anything past it 0.
  if (!(std::abs(span) > 1e-9f)) return std::abs(x - ref) <= 1e-9f ? 1.0f : 0.0f;
  return std::clamp((x - edge) / span, 0.0f, 1.0f);
}

// The speed ratio farthest from 1 (in log) of `count` mean speeds against their
// references; 1 when there is no reference to compare with.
float worst_ratio(const float* speed, const float* ref, int count) {
  float worst = 1.0f, worst_log = 0.0f;
  for (int i = 0; i < count; ++i) {
    if (!(ref[i] > 1e-6f)) continue;
    const float r = std::max(speed[i], 0.0f) / ref[i];
    const float l = r > 0.0f ? std::abs(std::log(r)) : 1e9f;
    if (l > worst_log) {
      worst_log = l;
      worst = r;
    }
  }
  return worst;
}

float timing_of(float ratio, float max_ratio) {
  if (!(ratio > 0.0f)) return 0.0f;
  return std::clamp(1.0f - std::abs(std::log(ratio)) / std::log(max_ratio), 0.0f, 1.0f);
}

// The direction of one leg segment (0 thigh, 1 shin, 2 foot) in the root frame.
Vec3 segment_dir(const LegFrame& f, int s, int k) {
  const Vec3 pts[4] = {f.hip[s], f.knee[s], f.ankle[s], f.tip[s]};
  const Vec3 d = glm::conjugate(f.root_rotation) * (pts[k + 1] - pts[k]);
  const float len = glm::length(d);
  return len > 1e-9f ? d / len : Vec3(0.0f, -1.0f, 0.0f);
}

}  // namespace

float QualityTerms::lowest() const { return std::min({reach, continuity, clearance, timing}); }

const char* quality_term_name(QualityTerm term) {
  switch (term) {
    case QualityTerm::kReach: return "reach";
    case QualityTerm::kContinuity: return "continuity";
    case QualityTerm::kClearance: return "clearance";
    case QualityTerm::kTiming: return "timing";
  }
  return "unknown";
}

float term_value(const QualityTerms& t, QualityTerm term) {
  switch (term) {
    case QualityTerm::kReach: return t.reach;
    case QualityTerm::kContinuity: return t.continuity;
    case QualityTerm::kClearance: return t.clearance;
    case QualityTerm::kTiming: return t.timing;
  }
  return 0.0f;
}

FrameMeasures measure_frames(const MotionAsset& a, std::span<const LegFrame> frames,
                             float cadence) {
  FrameMeasures m;
  m.ik_margin = frames.empty() ? 0.0f : 1e9f;
  float length[kSideCount];
  for (int s = 0; s < kSideCount; ++s) {
    const LegGeometry& g = a.leg(static_cast<Side>(s));
    length[s] = g.upper_length + g.lower_length;
  }
  // Per frame of the simulation, in seconds of play at this cadence.
  const float rate = a.cycle().fps * cadence;
  int swing_frames[kSideCount] = {};
  // Each frame's segment directions, kept for the next frame's turn.
  Vec3 dir[kSideCount][3], prev_dir[kSideCount][3];
  for (size_t i = 0; i < frames.size(); ++i) {
    const LegFrame& f = frames[i];
    for (int s = 0; s < kSideCount; ++s) {
      m.ik_margin = std::min(m.ik_margin, length[s] - glm::length(f.goal[s] - f.hip[s]));
      for (int k = 0; k < 3; ++k) {
        prev_dir[s][k] = dir[s][k];
        dir[s][k] = segment_dir(f, s, k);
      }
    }
    if (i == 0) continue;
    const LegFrame& p = frames[i - 1];
    for (int s = 0; s < kSideCount; ++s) {
      for (int k = 0; k < 3; ++k) {
        const float turn =
            std::acos(std::clamp(glm::dot(prev_dir[s][k], dir[s][k]), -1.0f, 1.0f));
        m.segment_speed[s][k] += turn * rate;
      }
      if (p.phase[s] == FootPhase::kFlying && f.phase[s] == FootPhase::kFlying) {
        m.swing_speed[s] += glm::length(f.ankle[s] - p.ankle[s]) * rate;
        ++swing_frames[s];
      }
    }
  }
  // Means, not peaks: a one-frame spike is the continuity term's to judge,
  // and a peak would let one spike of the source's own repair set the scale.
  const float steps = frames.size() > 1 ? static_cast<float>(frames.size() - 1) : 1.0f;
  for (int s = 0; s < kSideCount; ++s) {
    for (int k = 0; k < 3; ++k) m.segment_speed[s][k] /= steps;
    if (swing_frames[s] > 0) m.swing_speed[s] /= static_cast<float>(swing_frames[s]);
  }
  return m;
}

void grade_sample(const QualityReference& ref, const QualitySettings& set,
                  const FrameMeasures& m, QualitySample* q) {
  q->ik_margin = m.ik_margin;
  q->joint_speed_ratio = worst_ratio(&m.segment_speed[0][0], &ref.segment_speed[0][0], 6);
  q->swing_speed_ratio = worst_ratio(m.swing_speed, ref.swing_speed, kSideCount);

  QualityTerms& t = q->terms;
  // Reach: the margin against the source's, and the IK error and drift
  // against their discard thresholds.
  const float margin_ref = std::max(ref.ik_margin, 0.0f);
  const float margin_span = std::max(margin_ref, kMarginFloor * ref.leg_length);
  const float margin = falling(q->ik_margin, margin_ref, margin_ref - margin_span);
  const float ik = falling(q->ik_error,
                           std::min(ref.ik_error, kReferenceShare * set.max_ik_error),
                           set.max_ik_error);
  const float drift = falling(q->planted_drift,
                              std::min(ref.planted_drift, kReferenceShare * set.max_planted_drift),
                              set.max_planted_drift);
  t.reach = shaped(std::min({margin, ik, drift}));
  // Continuity and clearance: against the source's, to their discard edge.
  t.continuity = shaped(falling(q->joint_jump,
                                std::min(ref.joint_jump, kReferenceShare * set.max_joint_jump),
                                set.max_joint_jump));
  const float sep_edge = -set.collision_tolerance;
  t.clearance = shaped(falling(q->min_separation,
                               std::max(ref.min_separation, sep_edge + 1e-3f), sep_edge));
  t.timing = shaped(std::min(timing_of(q->joint_speed_ratio, set.max_timing_ratio),
                             timing_of(q->swing_speed_ratio, set.max_timing_ratio)));
  switch (q->reason) {
    case DiscardReason::kIk: t.reach = 0.0f; break;
    case DiscardReason::kContinuity: t.continuity = 0.0f; break;
    case DiscardReason::kCollision: t.clearance = 0.0f; break;
    case DiscardReason::kNone: break;
  }
  q->quality = q->valid() ? t.lowest() : 0.0f;
}

void grade_failed(QualitySample* q) {
  q->terms = QualityTerms{};
  q->quality = 0.0f;
}

QualityReference measure_reference(const MotionAsset& a) {
  QualityReference ref;
  for (int s = 0; s < kSideCount; ++s) {
    const LegGeometry& g = a.leg(static_cast<Side>(s));
    const float length = g.upper_length + g.lower_length;
    ref.leg_length = s == 0 ? length : std::min(ref.leg_length, length);
  }
  QualityTrace trace;
  const DeformParams neutral{};
  const QualitySample q = evaluate_quality(a, neutral, &trace);
  // A source whose own repair failed part way (ik_error 1e9) has no measures
  // to grade against; its samples then grade against the defaults.
  if (trace.frames.empty() || !std::isfinite(q.ik_error) || q.ik_error >= 1e9f) return ref;
  const FrameMeasures m = measure_frames(a, trace.frames, neutral.cadence);
  ref.measured = true;
  ref.ik_margin = m.ik_margin;
  ref.ik_error = q.ik_error;
  ref.planted_drift = q.planted_drift;
  ref.joint_jump = q.joint_jump;
  ref.min_separation = q.min_separation;
  for (int s = 0; s < kSideCount; ++s) {
    for (int k = 0; k < 3; ++k) ref.segment_speed[s][k] = m.segment_speed[s][k];
    ref.swing_speed[s] = m.swing_speed[s];
  }
  return ref;
}

}  // namespace gait
