#include "gait/runtime/motion_asset.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "gait/core/fk.h"
#include "gait/runtime/capsule.h"
#include "quality_terms.h"

namespace gait {
namespace {

Status validate_settings(const QualitySettings& s) {
  const float v[] = {s.max_ik_error, s.max_planted_drift, s.soft_ik_start,
                     s.max_joint_jump, s.thigh_radius, s.shin_radius,
                     s.foot_radius, s.collision_tolerance, s.max_pelvis_drop,
                     s.max_timing_ratio};
  for (float x : v)
    if (!std::isfinite(x) || x < 0.0f)
      return {StatusCode::kInvalidArgument,
              "quality settings must be finite and non-negative"};
  if (!(s.max_timing_ratio > 1.0f) || s.max_timing_ratio > 100.0f)
    return {StatusCode::kOutOfRange, "max_timing_ratio must be in (1, 100]"};
  if (s.soft_ik_start <= 0.5f || s.soft_ik_start > 1.0f)
    return {StatusCode::kOutOfRange, "soft_ik_start must be in (0.5, 1]"};
  // Radii are fractions of the leg length (a foot radius of 1e36 would
  // throw the run-time clearance push to infinity).
  if (s.thigh_radius > 0.5f || s.shin_radius > 0.5f || s.foot_radius > 0.5f)
    return {StatusCode::kOutOfRange, "capsule radii must be at most 0.5 (of the leg length)"};
  return Status::Ok();
}

std::string num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", static_cast<double>(v));
  return buf;
}

Status validate_axis(const ParamAxis& a, const char* name) {
  if (!std::isfinite(a.min) || !std::isfinite(a.max) || a.max < a.min || a.count < 1 ||
      a.count > 100000)
    return {StatusCode::kInvalidArgument,
            std::string("box.") + name + " needs finite min <= max and 1..100000 points; got min " +
                num(a.min) + ", max " + num(a.max) + ", count " + std::to_string(a.count)};
  return Status::Ok();
}

// Start frame of the first frame with phase `ph` whose previous frame has a
// different phase (circular); the cycle analysis makes each phase one run.
int phase_start(const std::vector<FootPhase>& phases, FootPhase ph) {
  const int n = static_cast<int>(phases.size());
  for (int i = 0; i < n; ++i)
    if (phases[i] == ph && phases[(i + n - 1) % n] != ph) return i;
  return 0;
}

}  // namespace

void MotionAsset::find_spine(MotionAsset* a) {
  const Cycle& c = a->cycle_;
  const Skeleton& sk = c.skeleton;
  const int j = c.joint_count();
  std::vector<int> below(static_cast<size_t>(j), 1);  // subtree sizes
  std::vector<char> leg(static_cast<size_t>(j), 0);   // a leg is in the subtree
  for (int s = 0; s < kSideCount; ++s) leg[static_cast<size_t>(c.legs.legs[s].upper)] = 1;
  for (int k = j - 1; k >= 0; --k) {  // parents precede children
    const int p = sk.parents[k];
    if (p == kNoJoint) continue;
    below[static_cast<size_t>(p)] += below[static_cast<size_t>(k)];
    leg[static_cast<size_t>(p)] |= leg[static_cast<size_t>(k)];
  }
  // Up from the hips through the largest branch without a leg, until a
  // joint with two or more limbs (branches of two joints or more) on it.
  int at = c.legs.hips;
  for (int guard = 0; guard < j; ++guard) {
    int best = kNoJoint, limbs = 0;
    for (int k = at + 1; k < j; ++k) {
      if (sk.parents[k] != at || leg[static_cast<size_t>(k)]) continue;
      if (below[static_cast<size_t>(k)] >= 2) ++limbs;
      if (best == kNoJoint || below[static_cast<size_t>(k)] > below[static_cast<size_t>(best)]) best = k;
    }
    if (at != c.legs.hips && limbs >= 2) break;  // `at` is the chest
    if (best == kNoJoint || below[static_cast<size_t>(best)] < 2) break;
    at = best;
    a->spine_.push_back(at);
  }
  if (a->spine_.empty() || a->spine_.size() > kMaxSpineJoints) {
    a->spine_.clear();
    return;
  }
  for (int k = 0; k < j; ++k)
    if (sk.is_descendant(k, a->spine_.front())) a->upper_body_.push_back(k);
  Vec3 f(0.0f);
  for (int i = 0; i < c.frame_count; ++i)
    f += glm::inverse(a->model(i)[a->chest()].rotation) * Vec3(0.0f, 0.0f, 1.0f);
  if (glm::length(f) > 1e-3f) a->chest_forward_ = glm::normalize(f);
}

Result<std::shared_ptr<const MotionAsset>> MotionAsset::prepare(Cycle cycle,
                                                                QualitySettings settings) {
  GAIT_RETURN_IF_ERROR(cycle.validate());
  GAIT_RETURN_IF_ERROR(validate_settings(settings));
  std::shared_ptr<MotionAsset> a(new MotionAsset());
  a->cycle_ = std::move(cycle);
  a->settings_ = settings;
  const Cycle& c = a->cycle_;
  const int n = c.frame_count, j = c.joint_count();
  a->model_.resize(static_cast<size_t>(n) * j);
  for (int f = 0; f < n; ++f)
    local_to_model_unchecked(c.skeleton.parents, c.frame(f),
                             std::span(a->model_.data() + static_cast<size_t>(f) * j, j));
  // Absurd but finite transforms in a loadable asset (huge or zero scales,
  // huge offsets or quaternions) would overflow FK and IK to NaN at run
  // time (tests/unit/regression_test.cpp). Each local and
  // model-space transform must be within 10 km, with scales of 0.001..1000
  // (either sign) and a near-unit rotation.
  auto sane = [](const Transform& t) {
    const Vec3 s = glm::abs(t.scale);
    return glm::length(t.translation) <= 1e4f &&
           std::abs(glm::length(t.rotation) - 1.0f) <= 0.5f &&
           glm::all(glm::greaterThanEqual(s, Vec3(1e-3f))) &&
           glm::all(glm::lessThanEqual(s, Vec3(1e3f)));
  };
  for (size_t i = 0; i < a->model_.size(); ++i)
    if (!sane(a->model_[i]) || !sane(c.locals[i]))
      return Status{StatusCode::kInvalidArgument,
                    "cycle poses must be finite, within 10 km of the root, with scales of "
                    "0.001..1000 and near-unit rotations"};
  for (int s = 0; s < kSideCount; ++s) {
    const LegJoints& l = c.legs.legs[s];
    LegGeometry& g = a->legs_[s];
    // Bone lengths from the animation (frame 0), which is what IK bends.
    const auto m0 = a->model(0);
    g.upper_length = glm::length(m0[l.lower].translation - m0[l.upper].translation);
    g.lower_length = glm::length(m0[l.foot].translation - m0[l.lower].translation);
    if (!(g.upper_length > 1e-4f) || !(g.lower_length > 1e-4f))
      return Status{StatusCode::kInvalidArgument, "leg bones have zero length"};
    g.tip = l.toe;
    if (g.tip == kNoJoint)
      for (int k = l.foot + 1; k < j; ++k)
        if (c.skeleton.parents[k] == l.foot) {
          g.tip = k;
          break;
        }
    const float leg = g.upper_length + g.lower_length;
    g.thigh_radius = settings.thigh_radius * leg;
    g.shin_radius = settings.shin_radius * leg;
    g.foot_radius = settings.foot_radius * leg;
    FootTimeline& t = a->timelines_[s];
    t.stance_start = phase_start(c.phases[s], FootPhase::kLanding);
    t.support_start = phase_start(c.phases[s], FootPhase::kSupporting);
    t.depart_start = phase_start(c.phases[s], FootPhase::kDeparting);
    t.flight_start = phase_start(c.phases[s], FootPhase::kFlying);
    for (int k = 0; k < j; ++k)
      if (c.skeleton.is_descendant(k, l.upper)) a->leg_chains_[s].push_back(k);
  }
  find_spine(a.get());
  // The continuity reference: the source's own largest per-frame turn of
  // each leg segment, in the root frame.
  auto segment_points = [&](int f, int s, Vec3 pts[4]) {
    const auto m = a->model(f);
    const LegJoints& l = c.legs.legs[s];
    pts[0] = m[l.upper].translation;
    pts[1] = m[l.lower].translation;
    pts[2] = m[l.foot].translation;
    pts[3] = a->legs_[s].tip != kNoJoint ? m[a->legs_[s].tip].translation
                                         : pts[2] + Vec3(0.0f, 0.0f, 0.01f);
  };
  for (int s = 0; s < kSideCount; ++s)
    for (int f = 0; f < n; ++f) {
      Vec3 p0[4], p1[4];
      segment_points(f, s, p0);
      segment_points((f + 1) % n, s, p1);
      for (int k = 0; k < 3; ++k) {
        const Vec3 d0 = glm::normalize(p0[k + 1] - p0[k]);
        const Vec3 d1 = glm::normalize(p1[k + 1] - p1[k]);
        const float turn = std::acos(std::clamp(glm::dot(d0, d1), -1.0f, 1.0f));
        a->source_turn_[s][k] = std::max(a->source_turn_[s][k], turn);
      }
    }
  // Capsule radii: shrink them (all by one factor) if the source cycle's own
  // legs would come within 1 cm, so the reference motion is
  // collision-free by definition, with room to spare.
  constexpr float kClearance = 0.01f;
  float k_scale = 1.0f;
  // Between frames too (the run time samples the cycle anywhere): four
  // sub-frames per frame, positions interpolated.
  for (int f4 = 0; f4 < 4 * n; ++f4) {
    const int f = f4 / 4;
    const float w = (f4 % 4) / 4.0f;
    Vec3 pl[4], pr[4], nl[4], nr[4];
    segment_points(f, 0, pl);
    segment_points(f, 1, pr);
    segment_points((f + 1) % n, 0, nl);
    segment_points((f + 1) % n, 1, nr);
    for (int k = 0; k < 4; ++k) {
      pl[k] += (nl[k] - pl[k]) * w;
      pr[k] += (nr[k] - pr[k]) * w;
    }
    float rl[3], rr[3];
    a->legs_[0].radii(rl);
    a->legs_[1].radii(rr);
    Capsule cl[3], cr[3];
    leg_capsules(pl[0], pl[1], pl[2], pl[3], rl, cl);
    leg_capsules(pr[0], pr[1], pr[2], pr[3], rr, cr);
    for (const Capsule& x : cl)
      for (const Capsule& y : cr) {
        const float dist = std::sqrt(closest_points_on_segments(x.a, x.b, y.a, y.b).distance_squared);
        const float r = x.radius + y.radius;
        if (r > 0.0f) k_scale = std::min(k_scale, (dist - kClearance) / r);
      }
  }
  k_scale = std::clamp(k_scale, 0.1f, 1.0f);
  for (LegGeometry& g : a->legs_) {
    g.thigh_radius *= k_scale;
    g.shin_radius *= k_scale;
    g.foot_radius *= k_scale;
  }
  // Last: the source's own measures need everything above.
  a->reference_ = measure_reference(*a);
  return std::shared_ptr<const MotionAsset>(std::move(a));
}

Status validate(const ParamBox& box) {
  GAIT_RETURN_IF_ERROR(validate_axis(box.turn, "turn"));
  GAIT_RETURN_IF_ERROR(validate_axis(box.stride, "stride"));
  GAIT_RETURN_IF_ERROR(validate_axis(box.facing, "facing"));
  GAIT_RETURN_IF_ERROR(validate_axis(box.cadence, "cadence"));
  if (!(box.cadence.min > 0.0f))
    return {StatusCode::kInvalidArgument,
            "box.cadence.min must be > 0, got " + num(box.cadence.min)};
  if (box.refine_levels < 0 || box.refine_levels > 8)
    return {StatusCode::kOutOfRange,
            "box.refine_levels must be 0..8, got " + std::to_string(box.refine_levels)};
  return Status::Ok();
}

Result<std::shared_ptr<const MotionAsset>> MotionAsset::create(
    Cycle cycle, QualitySettings settings, ParamBox box, std::vector<QualitySample> samples,
    std::vector<QualitySample> backward_samples) {
  GAIT_RETURN_IF_ERROR(validate(box));
  int valid = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const QualitySample& q = samples[i];
    const float v[] = {q.outcome.speed_along, q.outcome.speed_across, q.outcome.turn_rate,
                       q.outcome.facing_offset, q.quality, q.ik_error, q.ik_margin,
                       q.joint_speed_ratio, q.swing_speed_ratio};
    bool finite = q.params.is_finite();
    for (float x : v) finite = finite && std::isfinite(x);
    const QualityTerms& t = q.terms;
    bool in_unit = q.quality >= 0.0f && q.quality <= 1.0f;
    for (float x : {t.reach, t.continuity, t.clearance, t.timing})
      in_unit = in_unit && x >= 0.0f && x <= 1.0f;
    if (!finite || !in_unit || static_cast<int>(q.reason) >= kDiscardReasonCount)
      return Status{StatusCode::kInvalidArgument,
                    "quality sample " + std::to_string(i) +
                        " has non-finite values, a quality or quality term outside [0, 1] or "
                        "an unknown reason"};
    valid += q.valid();
  }
  Result<std::shared_ptr<const MotionAsset>> prepared =
      prepare(std::move(cycle), settings);
  if (!prepared.ok()) return prepared.status();
  // The backward walk, once the forward one is known good.
  std::shared_ptr<const MotionAsset> backward;
  if (!backward_samples.empty()) {
    Result<std::shared_ptr<const MotionAsset>> b =
        create(reversed((*prepared)->cycle()), settings, box, std::move(backward_samples));
    if (!b.ok())
      return Status{b.status().code(), "the backward walk: " + b.status().message()};
    backward = *std::move(b);
  }
  // prepare() made a fresh object that nobody else holds yet.
  auto* a = const_cast<MotionAsset*>(prepared->get());
  a->box_ = box;
  a->samples_ = std::move(samples);
  a->valid_count_ = valid;
  a->backward_ = std::move(backward);
  return prepared;
}

size_t MotionAsset::memory_size() const {
  size_t bytes = sizeof(MotionAsset);
  const Cycle& c = cycle_;
  for (const std::string& n : c.skeleton.names)
    bytes += sizeof(std::string) + (n.capacity() > 15 ? n.capacity() + 1 : 0);  // beyond the SSO buffer
  bytes += c.skeleton.parents.capacity() * sizeof(int) +
           c.skeleton.rest.capacity() * sizeof(Transform) +
           c.locals.capacity() * sizeof(Transform) + c.root.capacity() * sizeof(RootFrame);
  for (const auto& p : c.phases) bytes += p.capacity() * sizeof(FootPhase);
  bytes += samples_.capacity() * sizeof(QualitySample) + model_.capacity() * sizeof(Transform);
  for (const auto& l : leg_chains_) bytes += l.capacity() * sizeof(int);
  bytes += (spine_.capacity() + upper_body_.capacity()) * sizeof(int);
  if (backward_) bytes += backward_->memory_size();
  return bytes;
}

}  // namespace gait
