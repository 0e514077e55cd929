#include "gait/runtime/controller.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>

#include "gait/core/fk.h"

// GAIT_NO_SIMD builds the scalar code instead (it gives the same bits).
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(GAIT_NO_SIMD)
#include <emmintrin.h>
#define GAIT_CONTROLLER_SSE2 1
#endif

namespace gait {
namespace {

#ifdef GAIT_CONTROLLER_SSE2
// The sampling + FK pass of compute_pose() in SSE: one transform's
// quaternion (x, y, z, w) or vector (x, y, z, -) per register. Each lane does
// exactly the float operations of the scalar GLM code, in the same order, so
// the results are bit-identical to it (a - b is a + -b in IEEE arithmetic);
// only the work is done four lanes at a time.
static_assert(sizeof(Transform) == 10 * sizeof(float) && offsetof(Transform, rotation) == 12 &&
                  offsetof(Transform, scale) == 28,
              "Transform is translation, rotation (x, y, z, w), scale as 10 floats");
static_assert(sizeof(Quat) == 4 * sizeof(float), "Quat is x, y, z, w");

template <int i0, int i1, int i2, int i3>
inline __m128 lanes(__m128 v) {  // (v[i0], v[i1], v[i2], v[i3])
  return _mm_shuffle_ps(v, v, _MM_SHUFFLE(i3, i2, i1, i0));
}

// glm::dot of quaternions, (w*w' + x*x') + (y*y' + z*z'), in lane 0.
inline __m128 quat_dot(__m128 a, __m128 b) {
  const __m128 m = _mm_mul_ps(a, b);
  const __m128 s = _mm_add_ps(m, lanes<3, 2, 1, 0>(m));
  return _mm_add_ss(s, lanes<1, 1, 1, 1>(s));
}

// glm::normalize of a quaternion.
inline __m128 quat_normalize(__m128 q) {
  const __m128 len = _mm_sqrt_ss(quat_dot(q, q));
  if (_mm_cvtss_f32(len) <= 0.0f) return _mm_setr_ps(0.0f, 0.0f, 0.0f, 1.0f);
  return _mm_mul_ps(q, lanes<0, 0, 0, 0>(_mm_div_ss(_mm_set_ss(1.0f), len)));
}

// gait::nlerp: shortest arc, then glm::normalize.
inline __m128 quat_nlerp(__m128 a, __m128 b, __m128 t) {
  const __m128 flip = _mm_and_ps(lanes<0, 0, 0, 0>(_mm_cmplt_ss(quat_dot(a, b), _mm_setzero_ps())),
                                 _mm_set1_ps(-0.0f));
  b = _mm_xor_ps(b, flip);
  return quat_normalize(_mm_add_ps(a, _mm_mul_ps(_mm_sub_ps(b, a), t)));
}

inline __m128 quat_conjugate(__m128 q) {
  return _mm_xor_ps(q, _mm_setr_ps(-0.0f, -0.0f, -0.0f, 0.0f));
}

// glm's quaternion product p * q.
inline __m128 quat_mul(__m128 p, __m128 q) {
  const __m128 neg_w = _mm_setr_ps(0.0f, 0.0f, 0.0f, -0.0f);
  const __m128 neg = _mm_set1_ps(-0.0f);
  __m128 r = _mm_mul_ps(lanes<3, 3, 3, 3>(p), q);
  r = _mm_add_ps(r, _mm_xor_ps(_mm_mul_ps(lanes<0, 1, 2, 0>(p), lanes<3, 3, 3, 0>(q)), neg_w));
  r = _mm_add_ps(r, _mm_xor_ps(_mm_mul_ps(lanes<1, 2, 0, 1>(p), lanes<2, 0, 1, 1>(q)), neg_w));
  r = _mm_add_ps(r, _mm_xor_ps(_mm_mul_ps(lanes<2, 0, 1, 2>(p), lanes<1, 2, 0, 2>(q)), neg));
  return r;
}

// glm's q * v: v + ((uv * w) + uuv) * 2 with uv = cross(q.xyz, v) and
// uuv = cross(q.xyz, uv). glm::cross(a, b).x is a.y * b.z - b.y * a.z, and so
// on; c = a * b.yzx - a.yzx * b holds the same differences in lanes
// (z, x, y), so cross(a, b) = c.yzx and cross(a, b).yzx = c.zxy.
inline __m128 quat_rotate(__m128 q, __m128 v) {
  const __m128 q_yzx = lanes<1, 2, 0, 3>(q);
  const __m128 c1 = _mm_sub_ps(_mm_mul_ps(q, lanes<1, 2, 0, 3>(v)), _mm_mul_ps(q_yzx, v));
  const __m128 uv = lanes<1, 2, 0, 3>(c1);
  const __m128 c2 = _mm_sub_ps(_mm_mul_ps(q, lanes<2, 0, 1, 3>(c1)), _mm_mul_ps(q_yzx, uv));
  const __m128 uuv = lanes<1, 2, 0, 3>(c2);
  return _mm_add_ps(v, _mm_mul_ps(_mm_add_ps(_mm_mul_ps(uv, lanes<3, 3, 3, 3>(q)), uuv),
                                  _mm_set1_ps(2.0f)));
}

// Stores translation and rotation of `out` (its scale is left alone).
inline void store_tr(Transform& out, __m128 t, __m128 r) {
  float* f = &out.translation.x;
  _mm_storeu_ps(f, t);      // lane 3 lands on rotation.x ...
  _mm_storeu_ps(f + 3, r);  // ... which this overwrites
}
#endif

float approach(float value, float target, float alpha, float max_step) {
  const float step = std::clamp((target - value) * alpha, -max_step, max_step);
  return value + step;
}

bool finite2(const Vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

// True when keep_legs_apart() would find no capsule of the swinging leg
// closer than `clearance` to one of the other leg, so that it would leave
// `rep` as it is. Its capsules are (hip, knee), (knee, ankle), (ankle, tip)
// of each leg as solved. Two lower bounds of the distance of two segments
// settle most pairs: the gap of their bounding boxes, and the distance of
// their lines (|(a0 - b0) . n| for n normal to both, when they are not near
// parallel); with a margin far above their rounding (1e-4 m against ~1e-6 m)
// for legs a metre from the origin. A pair they do not settle gets the
// closest-point test keep_legs_apart() itself makes, on the same floats, so
// the answer is the one it would reach.
bool legs_clear(const LegPose fk[kSideCount], const LegRepair& rep,
                const float radii[kSideCount][3], int swing, float clearance) {
  constexpr float kMargin = 1e-4f;  // m
  // Segment i of leg s is points[s][i] -> points[s][i + 1]. (Read in place:
  // copies of the points would be stored and reloaded in pieces.)
  const Vec3* points[kSideCount][4];
  for (int s = 0; s < kSideCount; ++s) {
    points[s][0] = &fk[s].upper.translation;
    points[s][1] = &rep.leg[s].knee;
    points[s][2] = &rep.leg[s].ankle;
    points[s][3] = &rep.leg[s].tip;
  }
  const int other = 1 - swing;
  const Vec3* const* sw = points[swing];
  const Vec3* const* ot = points[other];
  // The pairs their boxes do not settle, one bit per (x, y) at 3 * x + y.
  unsigned open = 0;
#ifdef GAIT_CONTROLLER_SSE2
  {
    // One swinging segment against the other leg's three at once (lane y is
    // segment y; lane 3 is unused).
    auto lo = [&](int c) {
      return _mm_setr_ps(std::min((*ot[0])[c], (*ot[1])[c]), std::min((*ot[1])[c], (*ot[2])[c]),
                         std::min((*ot[2])[c], (*ot[3])[c]), 0.0f);
    };
    auto hi = [&](int c) {
      return _mm_setr_ps(std::max((*ot[0])[c], (*ot[1])[c]), std::max((*ot[1])[c], (*ot[2])[c]),
                         std::max((*ot[2])[c], (*ot[3])[c]), 0.0f);
    };
    const __m128 o_lo[3] = {lo(0), lo(1), lo(2)};
    const __m128 o_hi[3] = {hi(0), hi(1), hi(2)};
    const __m128 r_other = _mm_setr_ps(radii[other][0], radii[other][1], radii[other][2], 0.0f);
    const __m128 zero = _mm_setzero_ps();
    for (int x = 0; x < 3; ++x) {
      const Vec3& a0 = *sw[x];
      const Vec3& a1 = *sw[x + 1];
      __m128 g2 = zero;
      for (int c = 0; c < 3; ++c) {
        const __m128 a_lo = _mm_set1_ps(std::min(a0[c], a1[c]));
        const __m128 a_hi = _mm_set1_ps(std::max(a0[c], a1[c]));
        const __m128 g = _mm_max_ps(
            _mm_max_ps(_mm_sub_ps(o_lo[c], a_hi), _mm_sub_ps(a_lo, o_hi[c])), zero);
        g2 = _mm_add_ps(g2, _mm_mul_ps(g, g));
      }
      const __m128 need =
          _mm_add_ps(_mm_set1_ps(clearance + radii[swing][x] + kMargin), r_other);
      const int settled = _mm_movemask_ps(_mm_cmpge_ps(g2, _mm_mul_ps(need, need)));
      open |= static_cast<unsigned>(~settled & 7) << (3 * x);
    }
  }
#else
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) {
      const float need = clearance + radii[swing][x] + kMargin + radii[other][y];
      float g2 = 0.0f;
      for (int c = 0; c < 3; ++c) {
        const float a_lo = std::min((*sw[x])[c], (*sw[x + 1])[c]);
        const float a_hi = std::max((*sw[x])[c], (*sw[x + 1])[c]);
        const float b_lo = std::min((*ot[y])[c], (*ot[y + 1])[c]);
        const float b_hi = std::max((*ot[y])[c], (*ot[y + 1])[c]);
        const float g = std::max(std::max(b_lo - a_hi, a_lo - b_hi), 0.0f);
        g2 += g * g;
      }
      if (!(g2 >= need * need)) open |= 1u << (3 * x + y);
    }
  }
#endif
  for (int pair = 0; pair < 9; ++pair) {
    if (!(open >> pair & 1u)) continue;
    const int x = pair / 3, y = pair % 3;
    const Vec3& a0 = *sw[x];
    const Vec3& a1 = *sw[x + 1];
    const Vec3& b0 = *ot[y];
    const Vec3& b1 = *ot[y + 1];
    const float rx = radii[swing][x], ry = radii[other][y];
    const float need = clearance + rx + kMargin + ry;
    const Vec3 d1 = a1 - a0, d2 = b1 - b0;
    const Vec3 n = glm::cross(d1, d2);
    const float n2 = glm::dot(n, n);
    if (n2 > 1e-4f * glm::dot(d1, d1) * glm::dot(d2, d2)) {  // > ~0.6 degrees from parallel
      const float w = glm::dot(a0 - b0, n);
      if (w * w >= need * need * n2) continue;
    }
    const SegmentClosestPoints cp = closest_points_on_segments(a0, a1, b0, b1);
    if (std::sqrt(cp.distance_squared) - rx - ry < clearance) return false;
  }
  return true;
}

}  // namespace

Result<std::unique_ptr<Controller>> Controller::create(std::shared_ptr<const ParamIndex> index,
                                                       const ControllerSettings& s) {
  if (!index) return Status{StatusCode::kInvalidArgument, "controller: the ParamIndex is null"};
  const float pos[] = {s.turn_gain, s.max_turn_rate, s.smoothing_time, s.stride_rate,
                       s.turn_rate, s.facing_rate, s.cadence_rate, s.max_substep,
                       s.max_tick, s.requery_interval};
  for (float v : pos)
    if (!(v > 0.0f) || !std::isfinite(v))
      return Status{StatusCode::kInvalidArgument,
                    "controller settings: rates, times and gains must be positive and finite"};
  if (!(s.max_speed >= 0.0f) || !std::isfinite(s.max_speed) || !(s.stand_speed >= 0.0f) ||
      !std::isfinite(s.stand_speed))
    return Status{StatusCode::kInvalidArgument,
                  "controller settings: max_speed and stand_speed must be >= 0"};
  if (!(s.leg_clearance >= 0.0f && s.leg_clearance <= 0.1f))
    return Status{StatusCode::kInvalidArgument, "controller settings: leg_clearance must be 0..0.1 m"};
  if (!(s.max_substep >= 1e-3f && s.max_substep <= 1.0f && s.max_tick <= 10.0f))  // bounded work
    return Status{StatusCode::kInvalidArgument,  // per tick (fuzz finding, regression_test.cpp)
                  "controller settings: max_substep must be 0.001..1 s and max_tick <= 10 s"};
  std::unique_ptr<Controller> c(new Controller());
  c->index_ = std::move(index);
  c->asset_ = &c->index_->asset();
  c->settings_ = s;
  const Cycle& cy = c->asset_->cycle();
  c->v0_ = cy.cycle_length() / cy.duration();
  // As ParamIndex computes it.
  c->facing_period_ =
      static_cast<float>(2.0 * std::numbers::pi / c->index_->options().facing_unit);
  // Where to stand: the middle of each double-support interval (both feet
  // down); a clip without double support stands where a foot lands.
  const int n = cy.frame_count;
  int found = 0;
  for (int f = 0; f < n && found < 2; ++f) {
    auto both = [&](int i) {
      i = (i % n + n) % n;
      return cy.phase(Side::kLeft, i) != FootPhase::kFlying &&
             cy.phase(Side::kRight, i) != FootPhase::kFlying;
    };
    if (!both(f) || both(f - 1)) continue;
    int len = 0;
    while (len < n && both(f + len)) ++len;
    c->stand_frames_[found++] = std::fmod(f + 0.5f * (len - 1), static_cast<float>(n));
  }
  if (found == 0) {
    c->stand_frames_[0] = static_cast<float>(c->asset_->timeline(Side::kLeft).support_start);
    c->stand_frames_[1] = static_cast<float>(c->asset_->timeline(Side::kRight).support_start);
  } else if (found == 1) {
    c->stand_frames_[1] = c->stand_frames_[0];
  }
  c->unit_scale_ = std::all_of(cy.locals.begin(), cy.locals.end(),
                               [](const Transform& t) { return t.scale == Vec3(1.0f); });
  c->local_.resize(cy.joint_count());
  if (cy.joint_count() > kStackJoints)
    c->fk_scratch_.resize(16 * static_cast<size_t>(cy.joint_count()));
  // Joints whose local transform is the same (bit for bit) in every frame
  // are sampled once here: lerp(a, a, t) does not depend on t. Not the roots
  // (the pelvis drop lowers them) nor the solved leg joints (IK rewrites
  // them), whose locals change after sampling.
  c->animated_.assign(cy.joint_count(), 1);
  for (int k = 0; k < cy.joint_count(); ++k) {
    if (cy.skeleton.parents[k] == kNoJoint) continue;
    bool solved = false;
    for (const LegJoints& l : cy.legs.legs) solved |= k == l.upper || k == l.lower || k == l.foot;
    if (solved) continue;
    const Transform& first = cy.frame(0)[k];
    bool constant = true;
    for (int f = 1; f < n && constant; ++f)
      constant = std::memcmp(&cy.frame(f)[k], &first, sizeof(Transform)) == 0;
    if (!constant) continue;
    c->animated_[k] = 0;
    c->local_[k] = lerp(first, first, 0.0f);
  }
  // The leg chains may be refreshed in step when neither holds a joint of
  // the other or its parent.
  {
    const auto left = c->asset_->leg_chain(Side::kLeft);
    const auto right = c->asset_->leg_chain(Side::kRight);
    auto touches = [&](std::span<const int> a, std::span<const int> b) {
      for (int x : a)
        for (int y : b)
          if (x == y || cy.skeleton.parents[x] == y) return true;
      return false;
    };
    c->legs_interleave_ = !touches(left, right) && !touches(right, left);
  }
  c->model_.resize(cy.joint_count());
  c->reset();
  return c;
}

void Controller::reset() {
  u_ = stand_frames_[0];
  stand_at_ = u_;
  path_ = {};
  params_ = {0.0f, 0.0f, 0.0f, 1.0f};
  target_ = params_;
  quality_ = 1.0f;
  state_ = LocomotionState::kStanding;
  for (bool& l : locked_) l = false;
  since_query_ = 1e9f;
  has_stop_target_ = false;
  for (Vec3& p : push_) p = Vec3(0.0f);
  update_locks();
  compute_pose();
}

Status Controller::teleport(Vec2 position, float heading) {
  if (!finite2(position) || !std::isfinite(heading))
    return {StatusCode::kInvalidArgument, "teleport: position and heading must be finite"};
  path_.position = position;
  // The world facing is path heading + theta(u) + facing offset.
  path_.heading = wrap_angle(heading - params_.facing - sample_root(asset_->cycle(), u_).yaw);
  for (bool& l : locked_) l = false;
  for (Vec3& p : push_) p = Vec3(0.0f);
  has_stop_target_ = false;  // it was where the character was going from elsewhere
  update_locks();
  compute_pose();
  return Status::Ok();
}

float Controller::speed() const {
  return params_.stride * params_.cadence * v0_ * (state_ == LocomotionState::kStanding ? 0.0f : 1.0f);
}

float Controller::stopping_distance() const {
  const Cycle& c = asset_->cycle();
  const float n = static_cast<float>(c.frame_count);
  const float to_stand = std::min(circular_span(u_, stand_frames_[0], n),
                                  circular_span(u_, stand_frames_[1], n));
  return speed() * to_stand / (c.fps * std::max(params_.cadence, 1e-3f));
}

float Controller::next_stand_frame(float u) const {
  const float n = static_cast<float>(asset_->cycle().frame_count);
  const float a = circular_span(u, stand_frames_[0], n);
  const float b = circular_span(u, stand_frames_[1], n);
  return a <= b ? stand_frames_[0] : stand_frames_[1];
}

FootLock Controller::fk_lock_at(Side s, const PathState& path, const DeformParams& p,
                                float u) const {
  return fk_lock_at(s, ::gait::root_transform(asset_->cycle(), p, path, u), u);
}

FootLock Controller::fk_lock_at(Side s, const Transform& root, float u) const {
  const Cycle& c = asset_->cycle();
  const int n = c.frame_count;
  const float w = wrap_frames(u, static_cast<float>(n));
  const int i0 = std::min(static_cast<int>(w), n - 1);
  const int i1 = (i0 + 1) % n;
  const int foot = c.legs.leg(s).foot;
  const Transform m = lerp(asset_->model(i0)[foot], asset_->model(i1)[foot], w - i0);
  return {transform_point(root, m.translation), glm::normalize(root.rotation * m.rotation),
          m.rotation};
}

void Controller::update_target(Vec2 velocity, float heading) {
  float speed = glm::length(velocity);
  if (settings_.max_speed > 0.0f) speed = std::min(speed, settings_.max_speed);
  float turn_rate = 0.0f, facing = params_.facing;
  if (state_ == LocomotionState::kWalking) {
    const float travel = std::atan2(velocity.x, velocity.y);
    facing = wrap_angle(heading - travel);
    const float err = wrap_angle(travel - path_.heading);
    turn_rate = std::clamp(settings_.turn_gain * err, -settings_.max_turn_rate,
                           settings_.max_turn_rate);
  } else {
    // Stopping: finish the step with the parameters it has.
    target_ = params_;
    return;
  }
  const bool moved = std::abs(speed - last_speed_) > 0.02f ||
                     std::abs(turn_rate - last_query_.turn_rate) > 0.02f ||
                     std::abs(wrap_angle(facing - last_query_.facing_offset)) > 0.02f;
  if (!moved && since_query_ < settings_.requery_interval) return;
  since_query_ = 0.0f;
  last_speed_ = speed;
  last_query_.turn_rate = turn_rate;
  last_query_.facing_offset = facing;
  // Velocity before facing: where the quality space has no valid
  // deformation that walks at the desired speed and turn rate with the
  // desired facing offset (walking sideways, say), the character faces
  // closer to its travel. The offset is tried as asked and halved up to
  // kFacingRetries times; the candidate that best gives the speed and turn
  // rate wins, the facing error counting a quarter as much.
  const ParamIndexOptions& units = index_->options();
  Solved best;
  float best_err = 0.0f;
  for (int tries = 0; tries < kFacingRetries; ++tries) {
    const float f = facing * std::ldexp(1.0f, -tries);
    Solved c;
    if (!solve_target(speed, turn_rate, f, tries, &c)) break;  // no sample
    const float es = (c.speed - speed) / units.speed_unit;
    const float et = (c.turn_rate - turn_rate) / units.turn_rate_unit;
    const float ef = wrap_angle(c.params.facing - facing) / (4.0f * units.facing_unit);
    const float err = es * es + et * et + ef * ef;
    if (tries == 0 || err < best_err) {
      best = c;
      best_err = err;
    }
    if (std::abs(f) < 0.05f || err < 0.04f) break;  // facing ~0, or within 0.2 units
  }
  if (best.quality < 0.0f) return;  // no sample: keep the current target
  target_ = best.params;
  quality_ = best.quality;
}

int Controller::find_sample(const Outcome& want, int slot) {
  // ParamIndex::find() is the best (lowest score; ties to the nearer, then
  // the lower sample) of the k nearest samples (param_index.h). Moving the
  // query by d (key units) changes every distance and score by at most d,
  // so the answer stays while d is under half the lead of the best score
  // over the second best among the k, and over the (k+1)-th nearest
  // distance, the least score a sample from outside the k can reach (scores
  // are distance + a term >= 0). The controller asks again every
  // requery_interval with a desired outcome that has barely moved; inside
  // that margin the search is skipped.
  float key[4];
  index_->key_of(want, key);
  QueryCache& qc = query_cache_[slot];
  if (qc.sample >= 0) {
    const float d0 = key[0] - qc.key[0], d1 = key[1] - qc.key[1], d2 = key[2] - qc.key[2];
    float d3 = std::abs(key[3] - qc.key[3]);
    d3 = std::min(d3, std::abs(facing_period_ - d3));
    if (d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3 < qc.margin2) {
      return qc.sample;
    }
  }
  const int k = index_->options().k;
  ParamMatch near[ParamIndex::kMaxNeighbours + 1];
  int count = 0;
  const std::span<ParamMatch> out(near, static_cast<size_t>(k) + 1);
  if (!index_->nearest({want}, out, &count).ok() || count == 0) return -1;
  const int n = std::min(count, k);
  int b = 0;
  for (int i = 1; i < n; ++i) {
    const ParamMatch& m = near[i];
    const ParamMatch& best = near[b];
    if (m.score < best.score ||
        (m.score == best.score &&
         (m.distance < best.distance || (m.distance == best.distance && m.sample < best.sample))))
      b = i;
  }
  float lead = count > k ? near[k].distance : std::numeric_limits<float>::infinity();
  for (int i = 0; i < n; ++i)
    if (i != b) lead = std::min(lead, near[i].score);
  // Half the lead, less a margin for the rounding of distances (~1e-7 of
  // their size) and of the key difference.
  float extent = std::abs(near[b].score) + std::abs(lead);
  for (float c : key) extent = std::max(extent, std::abs(c));
  const float margin = 0.5f * (lead - near[b].score) - 1e-4f * (1.0f + extent);
  qc.sample = near[b].sample;
  std::copy(key, key + 4, qc.key);
  qc.margin2 = margin > 0.0f && std::isfinite(margin) ? margin * margin : -1.0f;
  return near[b].sample;
}

bool Controller::solve_target(float speed, float turn_rate, float facing, int slot, Solved* out) {
  Outcome want;
  want.speed_along = speed * std::cos(facing);
  want.speed_across = -speed * std::sin(facing);
  want.turn_rate = turn_rate;
  want.facing_offset = facing;
  const int sample = find_sample(want, slot);
  if (sample < 0) return false;
  const QualitySample& q = asset_->samples()[sample];
  // The sample anchors a neighbourhood the bake found valid: between it and
  // a grid neighbour that is valid too, solve for the parameters that give
  // the desired motion exactly; toward an invalid (or unknown) neighbour,
  // stay on the sample.
  const ParamBox& box = asset_->box();
  const auto samples = asset_->samples();
  const Cycle& c = asset_->cycle();
  const float cad = q.params.cadence;
  DeformParams t = q.params;
  const float s_exact = cad > 0.0f && v0_ > 0.0f ? speed / (cad * v0_) : q.params.stride;
  const float turn_exact = turn_rate * c.duration() / std::max(cad, 1e-3f);
  float lo[3] = {0.0f, 0.0f, 0.0f}, hi[3] = {0.0f, 0.0f, 0.0f};  // turn, stride, facing
  // Only samples that hold the whole grid have grid neighbours; a loaded box
  // may claim more, or more than int, points (fuzz finding, regression_test).
  const double grid =
      1.0 * box.turn.count * box.stride.count * box.facing.count * box.cadence.count;
  if (sample < grid && grid <= static_cast<double>(samples.size())) {
    int idx = sample;
    const int ic = idx % box.cadence.count;
    idx /= box.cadence.count;
    const int ifc = idx % box.facing.count;
    idx /= box.facing.count;
    const int is = idx % box.stride.count;
    const int it = idx / box.stride.count;
    const ParamAxis* axes[3] = {&box.turn, &box.stride, &box.facing};
    const int at[3] = {it, is, ifc};
    for (int axis = 0; axis < 3; ++axis) {
      const ParamAxis& ax = *axes[axis];
      if (ax.count < 2) continue;
      const float step = (ax.max - ax.min) / (ax.count - 1);
      for (int dir : {-1, 1}) {
        int nb[3] = {at[0], at[1], at[2]};
        nb[axis] += dir;
        if (nb[axis] < 0 || nb[axis] >= ax.count) continue;
        const QualitySample& n = samples[box.grid_index(nb[0], nb[1], nb[2], ic)];
        if (!n.valid() || n.quality < index_->options().min_quality) continue;
        (dir < 0 ? lo[axis] : hi[axis]) = step;
      }
    }
  }
  t.turn = std::clamp(turn_exact, q.params.turn - lo[0], q.params.turn + hi[0]);
  t.stride = std::max(0.0f, std::clamp(s_exact, q.params.stride - lo[1], q.params.stride + hi[1]));
  t.facing = std::clamp(facing, q.params.facing - lo[2], q.params.facing + hi[2]);
  out->params = t;
  out->quality = q.quality;
  out->speed = t.stride * cad * v0_;  // what these parameters give
  out->turn_rate = t.turn * cad / std::max(c.duration(), 1e-3f);
  return true;
}

void Controller::step(float h, Vec2 velocity, float heading) {
  float speed = glm::length(velocity);
  if (settings_.max_speed > 0.0f) speed = std::min(speed, settings_.max_speed);
  const bool want_stand = speed < settings_.stand_speed;
  if (want_stand) {
    if (state_ == LocomotionState::kWalking) {
      state_ = LocomotionState::kStopping;
      stand_at_ = next_stand_frame(u_);
      // The last step may stretch to reach a stop target, by at most half
      // the stride it had (0.5 at least, so a slow walk can still arrive).
      // Fixed for the whole stop: refitted every tick, a bound relative to
      // the current stride would compound (seen: stride 1 -> 40).
      stop_stride_limit_ = std::max(1.5f * params_.stride, 0.5f);
    }
  } else {
    state_ = LocomotionState::kWalking;
    has_stop_target_ = false;
  }
  since_query_ += h;
  if (state_ == LocomotionState::kStanding) {
    // Standing still: nothing moves; the stride is at rest for a clean start.
    params_.stride = 0.0f;
    params_.turn = 0.0f;
    return;
  }
  if (settings_.mode == ControllerMode::kBaselineB0) {
    // B0: play the cycle faster or slower and yaw the root toward the travel
    // direction; the stride, turn and facing stay those of the source.
    const float travel = std::atan2(velocity.x, velocity.y);
    const float err = wrap_angle(travel - path_.heading);
    if (state_ == LocomotionState::kWalking)
      path_.heading = wrap_angle(path_.heading + std::clamp(settings_.turn_gain * err,
                                                            -settings_.max_turn_rate,
                                                            settings_.max_turn_rate) * h);
    const float sp = state_ == LocomotionState::kWalking ? speed : 0.0f;
    target_ = {0.0f, 1.0f, 0.0f, std::clamp(sp / std::max(v0_, 1e-3f), 0.2f, 3.0f)};
    quality_ = 0.0f;
  } else {
    update_target(velocity, heading);
  }
  // Smooth and rate-limit toward the target.
  if (h != alpha_h_) {  // substeps of a tick, and most ticks, share h
    alpha_h_ = h;
    alpha_ = 1.0f - std::exp(-h / settings_.smoothing_time);
  }
  const float alpha = alpha_;
  params_.stride = approach(params_.stride, target_.stride, alpha, settings_.stride_rate * h);
  params_.turn = approach(params_.turn, target_.turn, alpha, settings_.turn_rate * h);
  const float df = wrap_angle(target_.facing - params_.facing);
  params_.facing = wrap_angle(params_.facing +
                              std::clamp(df * alpha, -settings_.facing_rate * h,
                                         settings_.facing_rate * h));
  params_.cadence = approach(params_.cadence, target_.cadence, alpha, settings_.cadence_rate * h);
  params_.cadence = std::max(params_.cadence, 0.05f);

  const Cycle& c = asset_->cycle();
  const float n = static_cast<float>(c.frame_count);
  if (state_ == LocomotionState::kStopping && has_stop_target_) {
    // Fit the last step: the source root covers `src` metres from here to
    // the stand frame; scale it to the distance left.
    const float left = circular_span(u_, stand_at_, n);
    const RootFrame a = sample_root(c, u_);
    RootFrame b = sample_root(c, fmod_frames(u_ + left, n));
    if (u_ + left >= n) {
      b.x += c.root[c.frame_count].x - c.root[0].x;
      b.z += c.root[c.frame_count].z - c.root[0].z;
    }
    const float src = std::hypot(b.x - a.x, b.z - a.z);
    // The distance left along the way the root is going (a target behind
    // or beside the character does not stretch the step).
    const Vec2 ahead(std::sin(path_.heading), std::cos(path_.heading));
    const float need = std::max(0.0f, glm::dot(stop_target_ - path_.position, ahead));
    if (src > 1e-3f) params_.stride = std::clamp(need / src, 0.0f, stop_stride_limit_);
    target_.stride = params_.stride;
  }
  float du = h * params_.cadence * c.fps;
  if (state_ == LocomotionState::kStopping) {
    const float left = circular_span(u_, stand_at_, n);
    if (du >= left) {
      du = left;
      state_ = LocomotionState::kStanding;
    }
  }
  const PathState before = path_;
  const float u_before = u_;
  advance_path(c, params_, u_, u_ + du, &path_);
  u_ = fmod_frames(u_ + du, n);
  if (state_ == LocomotionState::kStanding) u_ = stand_at_;
  update_locks(&before, u_before, du);
}

void Controller::update_locks(const PathState* before, float u_before, float du) {
  phases_u_ = u_;  // compute_pose() reuses the phases while u_ stays
  const float n = static_cast<float>(asset_->cycle().frame_count);
  for (int s = 0; s < kSideCount; ++s) {
    const Side side = static_cast<Side>(s);
    const PhaseState ph = phases_[s] = phase_state(*asset_, side, u_);
    if (ph.phase == FootPhase::kFlying || ph.phase == FootPhase::kLanding) {
      locked_[s] = false;
    } else if (!locked_[s]) {
      // The lock is the FK foot at the moment Supporting began, which this
      // step passed `a` frames after u_before: where the Landing goal was
      // converging to (the FK foot at u_ instead, up to a tick later, is
      // 1-3 cm further along when the deformation moves the animated foot
      // under the planted one, as a strafe does).
      const float a = before ? circular_span(u_before,
                                             static_cast<float>(asset_->timeline(side).support_start),
                                             n)
                             : 1e9f;
      if (a <= du) {
        PathState at = *before;
        advance_path(asset_->cycle(), params_, u_before, u_before + a, &at);
        locks_[s] = fk_lock_at(side, at, params_, u_before + a);
      } else {
        locks_[s] = fk_lock_at(side, path_, params_, u_);
      }
      // Where keep_legs_apart() had pushed the landing foot, if it had (at
      // most 3 passes of 10 cm), so the foot plants without a jump.
      locks_[s].position += Vec3(push_[s].x, 0.0f, push_[s].z);
      locked_[s] = true;
    }
  }
}

Status Controller::tick(float dt, Vec2 desired_velocity, float desired_heading,
                        TickReport* report) {
  if (!std::isfinite(dt) || dt < 0.0f)
    return {StatusCode::kInvalidArgument, "tick: dt must be finite and >= 0"};
  if (!finite2(desired_velocity) || !std::isfinite(desired_heading))
    return {StatusCode::kInvalidArgument, "tick: desired velocity and heading must be finite"};
  TickReport r;
  if (dt > settings_.max_tick) {
    dt = settings_.max_tick;
    r.clamped = true;
  }
  desired_heading = wrap_angle(desired_heading);
  if (dt > 0.0f) {
    const int steps = dt <= settings_.max_substep  // one substep: skip the ceil
                          ? 1
                          : std::max(1, static_cast<int>(std::ceil(dt / settings_.max_substep)));
    const float h = dt / steps;
    for (int i = 0; i < steps; ++i) step(h, desired_velocity, desired_heading);
    r.substeps = steps;
  }
  compute_pose();
  if (report) *report = r;
  return Status::Ok();
}

void Controller::compute_pose() {
  const Cycle& c = asset_->cycle();
  const int n = c.frame_count;
  const int i0 = std::min(static_cast<int>(u_), n - 1);
  const int i1 = (i0 + 1) % n;
  const float t = u_ - i0;
  const Transform* a = c.frame(i0).data();
  const Transform* b = c.frame(i1).data();
  const int* parents = c.skeleton.parents.data();
  const int j = c.joint_count();
  const uint8_t* animated = animated_.data();
  // Scratch for the SSE passes: per joint the model translation and
  // rotation (8 floats), then per joint the local ones (8 floats). On the
  // stack (hot in cache for every controller a thread ticks) unless the
  // skeleton is large.
  alignas(16) float stack_scratch[16 * kStackJoints];
  float* scratch = j <= kStackJoints ? stack_scratch : fk_scratch_.data();
  Transform* local = local_.data();
  Transform* model = model_.data();
  // Sampling, then FK (parents come before their children). A joint the
  // cycle never moves keeps the local sampled in create().
  if (unit_scale_) {
    // Every scale of the cycle is exactly 1, so skipping the scale terms
    // changes no bit of the result (1 * x == x, 1 + 0 * t == 1); the scales
    // of local_ and model_ stay at 1.
#ifdef GAIT_CONTROLLER_SSE2
    // Both passes read what they wrote from `scratch`, in whole registers,
    // not from local_ or model_, whose overlapping translation/rotation
    // stores could not be forwarded to the loads. Sampling first leaves the
    // FK pass the only chain (joint to parent).
    float* local_s = scratch + 8 * static_cast<size_t>(j);
    const __m128 vt = _mm_set1_ps(t);
    for (int k = 0; k < j; ++k) {
      __m128 lt, lr;
      if (animated[k]) {
        const float* fa = &a[k].translation.x;
        const float* fb = &b[k].translation.x;
        const __m128 ta = _mm_loadu_ps(fa);
        lt = _mm_add_ps(ta, _mm_mul_ps(_mm_sub_ps(_mm_loadu_ps(fb), ta), vt));
        lr = quat_nlerp(_mm_loadu_ps(fa + 3), _mm_loadu_ps(fb + 3), vt);
        store_tr(local[k], lt, lr);
      } else {
        lt = _mm_loadu_ps(&local[k].translation.x);
        lr = _mm_loadu_ps(&local[k].rotation.x);
      }
      _mm_storeu_ps(local_s + 8 * k, lt);
      _mm_storeu_ps(local_s + 8 * k + 4, lr);
    }
    for (int k = 0; k < j; ++k) {
      const __m128 lt = _mm_loadu_ps(local_s + 8 * k);
      const __m128 lr = _mm_loadu_ps(local_s + 8 * k + 4);
      const int p = parents[k];
      __m128 mt = lt, mr = lr;
      if (p != kNoJoint) {
        const __m128 pt = _mm_loadu_ps(scratch + 8 * p);
        const __m128 pr = _mm_loadu_ps(scratch + 8 * p + 4);
        mt = _mm_add_ps(pt, quat_rotate(pr, lt));
        mr = quat_mul(pr, lr);
      }
      _mm_storeu_ps(scratch + 8 * k, mt);
      _mm_storeu_ps(scratch + 8 * k + 4, mr);
      store_tr(model[k], mt, mr);
    }
#else
    for (int k = 0; k < j; ++k) {
      Transform& l = local[k];
      if (animated[k]) {
        l.translation = a[k].translation + (b[k].translation - a[k].translation) * t;
        l.rotation = nlerp(a[k].rotation, b[k].rotation, t);
      }
      const int p = parents[k];
      if (p == kNoJoint) {
        model[k] = l;
      } else {
        const Transform& m = model[p];
        model[k].translation = m.translation + m.rotation * l.translation;
        model[k].rotation = m.rotation * l.rotation;
      }
    }
#endif
  } else {
    for (int k = 0; k < j; ++k) {
      if (animated[k]) local[k] = lerp(a[k], b[k], t);
      const int p = parents[k];
      model[k] = p == kNoJoint ? local[k] : model[p] * local[k];
    }
  }
  root_ = ::gait::root_transform(c, params_, path_, u_);
  const Transform inv_root = inverse(root_);

  LegPose fk[kSideCount];
  FootGoalInput in[kSideCount];
  for (int s = 0; s < kSideCount; ++s) {
    const Side side = static_cast<Side>(s);
    const LegJoints& l = c.legs.legs[s];
    const LegGeometry& g = asset_->leg(side);
    fk[s].upper = model_[l.upper];
    fk[s].lower = model_[l.lower];
    fk[s].foot = model_[l.foot];
    fk[s].tip = g.tip != kNoJoint ? model_[g.tip].translation : model_[l.foot].translation;
    in[s].phase = phases_u_ == u_ ? phases_[s] : phase_state(*asset_, side, u_);
    if (in[s].phase.phase == FootPhase::kFlying) {
      // A Flying foot's goal is its FK pose (foot_target() reads no lock):
      // the FK foot stands in, nothing is sampled.
      in[s].lock = {model_[l.foot].translation, model_[l.foot].rotation, model_[l.foot].rotation};
    } else {
      FootLock lock;
      if (in[s].phase.phase == FootPhase::kLanding) {
        // Predict where the foot will plant: the FK foot at the start of
        // Supporting, with the parameters held.
        PathState ahead = path_;
        advance_path(c, params_, u_, u_ + in[s].phase.frames_to_support, &ahead);
        lock = fk_lock_at(side, ahead, params_, u_ + in[s].phase.frames_to_support);
      } else if (locked_[s]) {
        lock = locks_[s];
      } else {
        lock = fk_lock_at(side, root_, u_);  // root_ is the root at (path_, u_)
      }
      // Into root space, where the pose lives.
      in[s].lock = {transform_point(inv_root, lock.position),
                    glm::normalize(inv_root.rotation * lock.rotation), lock.source_rotation};
    }
    in[s].fk_source_rotation = model_[l.foot].rotation;
    in[s].tip_local = g.tip != kNoJoint
                          ? glm::conjugate(model_[l.foot].rotation) *
                                (model_[g.tip].translation - model_[l.foot].translation)
                          : Vec3(0.0f);
  }
  if (settings_.mode != ControllerMode::kGait) {
    // Baselines: the feet are whatever the (deformed) animation does.
    for (int s = 0; s < kSideCount; ++s) {
      const LegJoints& l = c.legs.legs[s];
      FootState& fs = feet_[s];
      fs.phase = in[s].phase.phase;
      fs.locked = false;
      fs.ankle_position = transform_point(root_, model_[l.foot].translation);
      fs.ik_residual = 0.0f;
    }
    return;
  }
  const QualitySettings& set = asset_->settings();
  const float max_drop = set.max_pelvis_drop * (asset_->leg(Side::kLeft).upper_length +
                                                asset_->leg(Side::kLeft).lower_length);
  LegRepair rep;
  if (!repair_legs(fk, in, set.soft_ik_start, max_drop, Vec3(0.0f, 0.0f, 1.0f), &rep).ok()) {
    // Degenerate legs: keep the animated pose rather than emit garbage.
    rep = {};
    for (int s = 0; s < kSideCount; ++s) {
      const LegJoints& l = c.legs.legs[s];
      rep.leg[s].upper_rotation = model_[l.upper].rotation;
      rep.leg[s].lower_rotation = model_[l.lower].rotation;
      rep.leg[s].foot_rotation = model_[l.foot].rotation;
    }
  }
  // keep_legs_apart() moves only the leg leg_to_move() names; with both
  // feet alike (double support) it only measures, and when no pair of
  // capsules is closer than the clearance it changes nothing either: skip it
  // then (legs_clear() gives the same answer).
  const int swing = leg_to_move(in);
  float radii[kSideCount][3];
  for (int s = 0; s < kSideCount; ++s) {
    const LegGeometry& g = asset_->leg(static_cast<Side>(s));
    radii[s][0] = g.thigh_radius;
    radii[s][1] = g.shin_radius;
    radii[s][2] = g.foot_radius;
  }
  if (swing < 0 || legs_clear(fk, rep, radii, swing, settings_.leg_clearance)) {
    for (Vec3& p : push_) p = Vec3(0.0f);
  } else {
    // Keep the swinging leg clear of the planted one through parameter
    // changes (fk[] holds the legs as lowered by the pelvis drop).
    FootTarget before[kSideCount] = {rep.goal[0], rep.goal[1]};
    keep_legs_apart(fk, in, radii, settings_.leg_clearance, 3, set.soft_ik_start,
                    Vec3(0.0f, 0.0f, 1.0f), &rep);
    // A Landing foot plants where it was pushed to (update_locks()).
    for (int s = 0; s < kSideCount; ++s)
      push_[s] = root_.rotation * (rep.goal[s].position - before[s].position);
  }
  // Lower the body by the pelvis drop.
  if (rep.pelvis_drop > 0.0f) {
    const float drop = rep.pelvis_drop;
    for (int k = 0; k < j; ++k) {
      model[k].translation.y -= drop;
      if (parents[k] == kNoJoint) local[k].translation.y -= drop;
    }
  }
  write_legs(rep.leg, scratch, rep.pelvis_drop > 0.0f ? rep.pelvis_drop : 0.0f);
  for (int s = 0; s < kSideCount; ++s) {
    const LegJoints& l = c.legs.legs[s];
    FootState& fs = feet_[s];
    fs.phase = in[s].phase.phase;
    fs.locked = locked_[s];
    fs.lock_position = locks_[s].position;
    fs.ankle_position = transform_point(root_, model_[l.foot].translation);
    fs.ik_residual = rep.leg[s].residual;
  }
}

void Controller::write_legs(const LegSolve leg[kSideCount], float* scratch, float drop) {
  // Write the leg rotations as locals and refresh the legs' model space.
  // The two chains are independent; walked in step, the CPU overlaps them.
  const Cycle& c = asset_->cycle();
  const int* parents = c.skeleton.parents.data();
  const std::span<const int> chain[kSideCount] = {asset_->leg_chain(Side::kLeft),
                                                 asset_->leg_chain(Side::kRight)};
  // The model rotation a solved joint is given, or null.
  auto solved = [&](int s, int k) -> const Quat* {
    const LegJoints& l = c.legs.legs[s];
    return k == l.upper   ? &leg[s].upper_rotation
           : k == l.lower ? &leg[s].lower_rotation
           : k == l.foot  ? &leg[s].foot_rotation
                          : nullptr;
  };
#ifdef GAIT_CONTROLLER_SSE2
  if (unit_scale_) {
    // As below, in SSE (bit-identical; see quat_mul()). Transforms come
    // from the FK pass's scratch, in whole registers (model_ and local_ were
    // just written piecewise): the model ones with the pelvis drop applied
    // here as it was to model_ (y - drop; x - 0 and z - 0 change no bit),
    // and, for joints after the first of a chain, whose parent is in it, as
    // this refresh rewrote them.
    const float* local_s = scratch + 8 * static_cast<size_t>(c.joint_count());
    const __m128 lowered = _mm_setr_ps(0.0f, drop, 0.0f, 0.0f);
    auto write = [&](int s, size_t i, int k) {
      const int p = parents[k];
      __m128 pt = _mm_setzero_ps(), pr = _mm_setr_ps(0.0f, 0.0f, 0.0f, 1.0f);
      if (p != kNoJoint) {
        pt = _mm_loadu_ps(scratch + 8 * static_cast<size_t>(p));
        pr = _mm_loadu_ps(scratch + 8 * static_cast<size_t>(p) + 4);
        if (i == 0) pt = _mm_sub_ps(pt, lowered);
      }
      __m128 lt = _mm_loadu_ps(local_s + 8 * static_cast<size_t>(k));
      if (p == kNoJoint) lt = _mm_sub_ps(lt, lowered);  // a root's local was lowered too
      __m128 lr;
      if (const Quat* want = solved(s, k)) {
        lr = quat_normalize(quat_mul(quat_conjugate(pr), _mm_loadu_ps(&want->x)));
        _mm_storeu_ps(&local_[k].rotation.x, lr);
      } else {
        lr = _mm_loadu_ps(local_s + 8 * static_cast<size_t>(k) + 4);
      }
      __m128 mt = lt, mr = lr;
      if (p != kNoJoint) {
        mt = _mm_add_ps(pt, quat_rotate(pr, lt));
        mr = quat_mul(pr, lr);
      }
      _mm_storeu_ps(scratch + 8 * static_cast<size_t>(k), mt);
      _mm_storeu_ps(scratch + 8 * static_cast<size_t>(k) + 4, mr);
      store_tr(model_[k], mt, mr);
    };
    if (legs_interleave_) {
      const size_t len = std::max(chain[0].size(), chain[1].size());
      for (size_t i = 0; i < len; ++i)
        for (int s = 0; s < kSideCount; ++s)
          if (i < chain[s].size()) write(s, i, chain[s][i]);
    } else {
      for (int s = 0; s < kSideCount; ++s)
        for (size_t i = 0; i < chain[s].size(); ++i) write(s, i, chain[s][i]);
    }
    return;
  }
#endif
  (void)scratch;
  (void)drop;
  for (int s = 0; s < kSideCount; ++s) {
    for (int k : chain[s]) {
      const int p = parents[k];
      const Quat parent_rot = p == kNoJoint ? Quat(1, 0, 0, 0) : model_[p].rotation;
      if (const Quat* want = solved(s, k))
        local_[k].rotation = glm::normalize(glm::conjugate(parent_rot) * *want);
      model_[k] = p == kNoJoint ? local_[k] : model_[p] * local_[k];
    }
  }
}

}  // namespace gait
