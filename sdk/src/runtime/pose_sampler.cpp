#include "gait/runtime/pose_sampler.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "gait/runtime/motion_asset.h"

// GAIT_NO_SIMD builds the scalar code instead (it gives the same bits).
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(GAIT_NO_SIMD)
#include <emmintrin.h>
#define GAIT_POSE_SSE2 1
#endif

namespace gait {
namespace {

#ifdef GAIT_POSE_SSE2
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

// What both jobs need of their inputs (the cheap test run() makes; the
// message comes from check_pose() only when it fails).
inline bool pose_usable(const MotionAsset* asset, const PoseLayout* layout,
                        std::span<Transform> local, std::span<Transform> model,
                        std::span<float> scratch) {
  if (!asset || !layout) return false;
  const int j = layout->joint_count();
  const size_t joints = static_cast<size_t>(j);
  return asset->cycle().joint_count() == j && local.size() >= joints && model.size() >= joints &&
         scratch.size() >= pose_scratch_floats(j);
}

Status check_pose(const MotionAsset* asset, const PoseLayout* layout, std::span<Transform> local,
                  std::span<Transform> model, std::span<float> scratch, const char* job) {
  if (!asset || !layout)
    return {StatusCode::kInvalidArgument, std::string(job) + ": asset and layout are required"};
  const int j = asset->cycle().joint_count();
  if (layout->joint_count() != j)
    return {StatusCode::kInvalidArgument,
            std::string(job) + ": the layout was made for another skeleton"};
  const size_t joints = static_cast<size_t>(j);
  if (local.size() < joints || model.size() < joints || scratch.size() < pose_scratch_floats(j))
    return {StatusCode::kInvalidArgument, std::string(job) + ": an output span is too short"};
  return Status::Ok();
}

}  // namespace

PoseLayout::PoseLayout(const MotionAsset& asset, std::pmr::memory_resource* memory)
    : animated_(memory) {
  const Cycle& cy = asset.cycle();
  const int n = cy.frame_count;
  unit_scale_ = std::all_of(cy.locals.begin(), cy.locals.end(),
                            [](const Transform& t) { return t.scale == Vec3(1.0f); });
  // Joints whose local transform is the same (bit for bit) in every frame
  // are sampled once: lerp(a, a, t) does not depend on t. Not the roots
  // (the pelvis drop lowers them), the solved leg joints (IK rewrites them)
  // nor the spine (the upper body's twist rewrites it), whose locals change
  // after sampling.
  animated_.assign(static_cast<size_t>(cy.joint_count()), 1);
  const std::span<const int> spine = asset.spine();
  for (int k = 0; k < cy.joint_count(); ++k) {
    if (cy.skeleton.parents[k] == kNoJoint) continue;
    bool solved = std::find(spine.begin(), spine.end(), k) != spine.end();
    for (const LegJoints& l : cy.legs.legs) solved |= k == l.upper || k == l.lower || k == l.foot;
    if (solved) continue;
    const Transform& first = cy.frame(0)[k];
    bool constant = true;
    for (int f = 1; f < n && constant; ++f)
      constant = std::memcmp(&cy.frame(f)[k], &first, sizeof(Transform)) == 0;
    if (constant) animated_[static_cast<size_t>(k)] = 0;
  }
  const auto left = asset.leg_chain(Side::kLeft);
  const auto right = asset.leg_chain(Side::kRight);
  auto touches = [&](std::span<const int> a, std::span<const int> b) {
    for (int x : a)
      for (int y : b)
        if (x == y || cy.skeleton.parents[x] == y) return true;
    return false;
  };
  legs_independent_ = !touches(left, right) && !touches(right, left);
}

void PoseLayout::fill_constant_locals(const MotionAsset& asset, std::span<Transform> local) const {
  const Cycle& cy = asset.cycle();
  const size_t j = std::min(local.size(), animated_.size());
  for (size_t k = 0; k < j; ++k) {
    if (animated_[k]) continue;
    const Transform& first = cy.frame(0)[static_cast<int>(k)];
    local[k] = lerp(first, first, 0.0f);
  }
}

Status PoseSamplingJob::validate() const {
  GAIT_RETURN_IF_ERROR(check_pose(asset, layout, local, model, scratch, "PoseSamplingJob"));
  const float n = static_cast<float>(asset->cycle().frame_count);
  if (!(frame >= 0.0f && frame <= n))
    return {StatusCode::kInvalidArgument, "PoseSamplingJob: frame must be in [0, N]"};
  return Status::Ok();
}

Status PoseSamplingJob::run() const {
  if (!pose_usable(asset, layout, local, model, scratch) ||
      !(frame >= 0.0f && frame <= static_cast<float>(asset->cycle().frame_count)))
    return validate();
  const Cycle& c = asset->cycle();
  const int n = c.frame_count;
  const int i0 = std::min(static_cast<int>(frame), n - 1);
  const int i1 = (i0 + 1) % n;
  const float t = frame - i0;
  const Transform* a = c.frame(i0).data();
  const Transform* b = c.frame(i1).data();
  const int* parents = c.skeleton.parents.data();
  const int j = c.joint_count();
  Transform* local = this->local.data();
  Transform* model = this->model.data();
  float* scratch = this->scratch.data();
  (void)scratch;  // the SSE passes' only
  // Sampling, then FK (parents come before their children). A joint the
  // cycle never moves keeps the local PoseLayout::fill_constant_locals()
  // wrote.
  const uint8_t* animated = layout->animated_flags().data();
  if (layout->unit_scale()) {
    // Every scale of the cycle is exactly 1, so skipping the scale terms
    // changes no bit of the result (1 * x == x, 1 + 0 * t == 1); the scales
    // of `local` and `model` stay at 1.
#ifdef GAIT_POSE_SSE2
    // Both passes read what they wrote from `scratch`, in whole registers,
    // not from `local` or `model`, whose overlapping translation/rotation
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
  return Status::Ok();
}

Status LegWriteJob::validate() const {
  GAIT_RETURN_IF_ERROR(check_pose(asset, layout, local, model, scratch, "LegWriteJob"));
  if (legs.size() < static_cast<size_t>(kSideCount))
    return {StatusCode::kInvalidArgument, "LegWriteJob: give one LegSolve per side"};
  if (!(pelvis_drop >= 0.0f) || !std::isfinite(pelvis_drop))
    return {StatusCode::kInvalidArgument, "LegWriteJob: pelvis_drop must be finite and >= 0"};
  return Status::Ok();
}

Status LegWriteJob::run() const {
  if (!pose_usable(asset, layout, local, model, scratch) ||
      legs.size() < static_cast<size_t>(kSideCount) || !(pelvis_drop >= 0.0f) ||
      !std::isfinite(pelvis_drop))
    return validate();
  const Cycle& c = asset->cycle();
  const int* parents = c.skeleton.parents.data();
  const int j = c.joint_count();
  const float drop = pelvis_drop;
  Transform* const local = this->local.data();
  Transform* const model = this->model.data();
  float* const scratch = this->scratch.data();
  // Lower the body by the pelvis drop.
  if (drop > 0.0f) {
    for (int k = 0; k < j; ++k) {
      model[k].translation.y -= drop;
      if (parents[k] == kNoJoint) local[k].translation.y -= drop;
    }
  }
  // Write the leg rotations as locals and refresh the legs' model space.
  // The two chains are independent; walked in step, the CPU overlaps them.
  const std::span<const int> chain[kSideCount] = {asset->leg_chain(Side::kLeft),
                                                 asset->leg_chain(Side::kRight)};
  const LegSolve* leg = legs.data();
  // The model rotation a solved joint is given, or null.
  auto solved = [&](int s, int k) -> const Quat* {
    const LegJoints& l = c.legs.legs[s];
    return k == l.upper   ? &leg[s].upper_rotation
           : k == l.lower ? &leg[s].lower_rotation
           : k == l.foot  ? &leg[s].foot_rotation
                          : nullptr;
  };
#ifdef GAIT_POSE_SSE2
  if (layout->unit_scale()) {
    // As below, in SSE (bit-identical; see quat_mul()). Transforms come
    // from the FK pass's scratch, in whole registers (`model` and `local` were
    // just written piecewise): the model ones with the pelvis drop applied
    // here as it was to `model` (y - drop; x - 0 and z - 0 change no bit),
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
        _mm_storeu_ps(&local[k].rotation.x, lr);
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
      store_tr(model[k], mt, mr);
    };
    if (layout->legs_independent()) {
      const size_t len = std::max(chain[0].size(), chain[1].size());
      for (size_t i = 0; i < len; ++i)
        for (int s = 0; s < kSideCount; ++s)
          if (i < chain[s].size()) write(s, i, chain[s][i]);
    } else {
      for (int s = 0; s < kSideCount; ++s)
        for (size_t i = 0; i < chain[s].size(); ++i) write(s, i, chain[s][i]);
    }
    return Status::Ok();
  }
#endif
  (void)scratch;
  for (int s = 0; s < kSideCount; ++s) {
    for (int k : chain[s]) {
      const int p = parents[k];
      const Quat parent_rot = p == kNoJoint ? Quat(1, 0, 0, 0) : model[p].rotation;
      if (const Quat* want = solved(s, k))
        local[k].rotation = glm::normalize(glm::conjugate(parent_rot) * *want);
      model[k] = p == kNoJoint ? local[k] : model[p] * local[k];
    }
  }
  return Status::Ok();
}

}  // namespace gait
