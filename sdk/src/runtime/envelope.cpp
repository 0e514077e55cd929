#include "gait/runtime/envelope.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace gait {
namespace {

constexpr float kFloor = 1e-3f;

float axis_step(const ParamAxis& a) {
  return a.count > 1 ? (a.max - a.min) / static_cast<float>(a.count - 1) : 0.0f;
}

float ground_speed(const Outcome& o) { return std::hypot(o.speed_along, o.speed_across); }

void widen(MotionRange* r, float v) {
  r->min = r->sample_count ? std::min(r->min, v) : v;
  r->max = r->sample_count ? std::max(r->max, v) : v;
  ++r->sample_count;
}

std::string num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(v));
  return buf;
}

}  // namespace

EnvelopeTolerances envelope_tolerances(const ParamBox& box, float cycle_seconds,
                                       float neutral_speed, const ParamIndexOptions& units) {
  EnvelopeTolerances t;
  const float cmax = box.cadence.count > 1 ? box.cadence.max : box.cadence.min;
  t.turn_rate = std::max(
      kFloor, cycle_seconds > 0.0f ? 0.5f * axis_step(box.turn) * cmax / cycle_seconds : 0.0f);
  t.speed = std::max(kFloor, 0.5f * axis_step(box.stride) * cmax * neutral_speed);
  const float half_facing = 0.5f * axis_step(box.facing);
  t.facing = std::max(kFloor, std::min(half_facing, 0.25f));
  const float ds = t.speed / units.speed_unit;
  const float dt = t.turn_rate / units.turn_rate_unit;
  const float df = std::max(kFloor, half_facing) / units.facing_unit;
  t.motion = std::sqrt(2.0f * ds * ds + dt * dt + df * df);
  return t;
}

MotionRange speed_range(std::span<const QualitySample> samples, float min_quality,
                        const EnvelopeTolerances& tol, float turn_rate) {
  MotionRange r;
  for (const QualitySample& q : samples) {
    if (!qualifies(q, min_quality)) continue;
    if (std::abs(wrap_angle(q.outcome.facing_offset)) > tol.facing) continue;
    if (std::abs(q.outcome.turn_rate - turn_rate) > tol.turn_rate) continue;
    widen(&r, ground_speed(q.outcome));
  }
  return r;
}

MotionRange turn_rate_range(std::span<const QualitySample> samples, float min_quality,
                            const EnvelopeTolerances& tol, float speed) {
  MotionRange r;
  for (const QualitySample& q : samples) {
    if (!qualifies(q, min_quality)) continue;
    if (std::abs(wrap_angle(q.outcome.facing_offset)) > tol.facing) continue;
    if (std::abs(ground_speed(q.outcome) - speed) > tol.speed) continue;
    widen(&r, q.outcome.turn_rate);
  }
  return r;
}

Envelope::Envelope(std::shared_ptr<const ParamIndex> index) : index_(std::move(index)) {
  const MotionAsset& a = index_->asset();
  const Cycle& c = a.cycle();
  const float seconds = c.duration();
  tolerances_ = envelope_tolerances(a.box(), seconds,
                                    seconds > 0.0f ? c.cycle_length() / seconds : 0.0f,
                                    index_->options());
}

Result<MotionRange> Envelope::speed_range(float turn_rate) const {
  if (!std::isfinite(turn_rate))
    return Status{StatusCode::kInvalidArgument, "turn_rate must be finite, got " + num(turn_rate)};
  const MotionRange r = gait::speed_range(index_->asset().samples(), index_->options().min_quality,
                                          tolerances_, turn_rate);
  if (r.sample_count == 0)
    return Status{StatusCode::kNotFound, "no valid sample turns at " + num(turn_rate) +
                                             " rad/s (tolerance " + num(tolerances_.turn_rate) +
                                             ")"};
  return r;
}

Result<MotionRange> Envelope::turn_rate_range(float speed) const {
  if (!std::isfinite(speed) || speed < 0.0f)
    return Status{StatusCode::kInvalidArgument,
                  "speed must be finite and >= 0, got " + num(speed)};
  const MotionRange r = gait::turn_rate_range(index_->asset().samples(),
                                              index_->options().min_quality, tolerances_, speed);
  if (r.sample_count == 0)
    return Status{StatusCode::kNotFound, "no valid sample walks at " + num(speed) +
                                             " m/s (tolerance " + num(tolerances_.speed) + ")"};
  return r;
}

Result<MotionCheck> Envelope::check_motion(float speed, float turn_rate, float facing) const {
  if (!std::isfinite(speed) || speed < 0.0f || !std::isfinite(turn_rate) || !std::isfinite(facing))
    return Status{StatusCode::kInvalidArgument,
                  "motion needs a finite speed >= 0, turn_rate and facing_offset; got " +
                      num(speed) + ", " + num(turn_rate) + ", " + num(facing)};
  ParamMatch m;
  int count = 0;
  GAIT_RETURN_IF_ERROR(index_->nearest({outcome_of(speed, turn_rate, facing)},
                                       std::span(&m, 1), &count));
  if (count < 1) return Status{StatusCode::kInternal, "the index returned no sample"};
  const QualitySample& best = index_->asset().samples()[static_cast<size_t>(m.sample)];
  MotionCheck r;
  r.distance = m.distance;
  r.valid = m.distance <= tolerances_.motion;
  r.sample = m.sample;
  r.quality = best.quality;
  r.speed = ground_speed(best.outcome);
  r.turn_rate = best.outcome.turn_rate;
  r.facing = wrap_angle(best.outcome.facing_offset);
  return r;
}

}  // namespace gait
