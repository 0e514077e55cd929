#include "gait/runtime/two_bone_ik.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace gait {
namespace {

// Below this sine the posed knee counts as straight (~0.06 degrees): its
// hinge can no longer be read from the joint positions.
constexpr float kStraightKneeSin = 1e-3f;
// The knee bend (sine of its angle) from which the posed hinge axis is taken
// whole for the thigh's frame; between kStraightKneeSin and this it fades in.
constexpr float kHingeTrustSin = 0.05f;
// The posed hinge counts fully while within 60 degrees of the new hinge
// (cos >= 0.5), and fades out toward square.
constexpr float kHingeAgreeCos = 0.5f;

bool finite(const Quat& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) &&
         std::isfinite(q.w);
}

std::string str(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(%g, %g, %g)", v.x, v.y, v.z);
  return buf;
}
std::string str(const Quat& q) {
  char buf[112];
  std::snprintf(buf, sizeof(buf), "(w %g, x %g, y %g, z %g)", q.w, q.x, q.y,
                q.z);
  return buf;
}
std::string str(float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

Status invalid(const std::string& what) {
  return {StatusCode::kInvalidArgument, "TwoBoneIkJob: " + what};
}

Status check_transform(const char* name, const Transform& t) {
  if (!is_finite(t.translation)) {
    return invalid(std::string(name) +
                   ".translation is not finite: " + str(t.translation));
  }
  if (!finite(t.rotation)) {
    return invalid(std::string(name) +
                   ".rotation is not finite: " + str(t.rotation));
  }
  return Status::Ok();
}

// A unit vector perpendicular to the unit vector `u`, chosen from the axis u
// is least aligned with, so the choice is deterministic.
Vec3 any_perpendicular(const Vec3& u) {
  const Vec3 a =
      std::abs(u.x) < std::abs(u.y)
          ? (std::abs(u.x) < std::abs(u.z) ? Vec3(1, 0, 0) : Vec3(0, 0, 1))
          : (std::abs(u.y) < std::abs(u.z) ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
  return glm::normalize(glm::cross(u, a));
}

// Rotation about the unit `axis` by the angle whose cosine and sine are
// (c, s), from unit vectors. Half-angle identities instead of trig: one sqrt
// for the better-conditioned half, the other from sin = 2 sin(h) cos(h);
// exact at 180 degrees.
Quat rotation_about(const Vec3& axis, float c, float s) {
  float w, k;
  if (c >= 0.0f) {
    w = std::sqrt(0.5f * (1.0f + std::min(c, 1.0f)));
    k = 0.5f * s / w;
  } else {
    k = std::sqrt(0.5f * (1.0f - std::max(c, -1.0f)));
    if (s < 0.0f) k = -k;
    w = 0.5f * s / k;
  }
  return glm::normalize(Quat(w, axis.x * k, axis.y * k, axis.z * k));
}

// True when every check of validate() passes, without building a Status.
// x - x is 0 for a finite x and NaN otherwise, so one sum tests them all.
bool passes_checks(const TwoBoneIkJob& j, float upper2, float lower2) {
  if (j.start_correction == nullptr || j.mid_correction == nullptr) {
    return false;
  }
  float z = 0.0f;
  for (const Transform* t : {&j.start, &j.mid, &j.end}) {
    z += (t->translation.x - t->translation.x) +
         (t->translation.y - t->translation.y) +
         (t->translation.z - t->translation.z) +
         (t->rotation.x - t->rotation.x) + (t->rotation.y - t->rotation.y) +
         (t->rotation.z - t->rotation.z) + (t->rotation.w - t->rotation.w);
  }
  z += (j.target.x - j.target.x) + (j.target.y - j.target.y) +
       (j.target.z - j.target.z) + (j.pole.x - j.pole.x) +
       (j.pole.y - j.pole.y) + (j.pole.z - j.pole.z);
  constexpr float kMin2 = kTwoBoneIkMinBoneLength * kTwoBoneIkMinBoneLength;
  return z == 0.0f && j.soft_start >= 0.0f && j.soft_start <= 1.0f &&
         j.weight >= 0.0f && j.weight <= 1.0f && upper2 >= kMin2 &&
         lower2 >= kMin2;
}

// The bend direction of the solved leg: a unit vector perpendicular to `u`
// (the hip->target direction) pointing from the hip->target line to the knee.
// See the header for the rules; here is why they are built this way:
//  - n_knee (posed hinge) and n_pole (plane of hip, posed ankle and pole) are
//    both scaled by the sine of their own conditioning, so whichever is well
//    defined dominates and neither switches on a threshold. The weaker one is
//    flipped to agree with the stronger: a nearly straight, slightly
//    hyperextended knee then takes its side from the pole.
//  - n_pole is further scaled by `alpha`, the pole's conditioning against the
//    target line, so a pole on that line has no say ("keep the previous
//    plane").
//  - The pole's own direction is weighted by how well it agrees with the
//    reference side, |v_pole . v_ref|, and taken with the reference's sign:
//    when the target passes near the hip-pole line the pole plane spins
//    about it, and the knee then swings back to the reference plane instead
//    of flipping across.
Vec3 bend_direction(const Vec3& u, const Vec3& ab, const Vec3& bc, float upper,
                    float lower, const Vec3& se, const Vec3& sp, float tiny) {
  // Pole against the target line.
  const float sp_len = glm::length(sp);
  Vec3 v_pole(0.0f);
  float alpha = 0.0f;
  if (sp_len > tiny) {
    const Vec3 wp = sp - u * glm::dot(sp, u);
    const float wp_len = glm::length(wp);
    const float x = std::min(1.0f, wp_len / (sp_len * kTwoBoneIkPoleFadeSin));
    alpha = x * x * (3.0f - 2.0f * x);  // smoothstep
    if (wp_len > 0.0f) v_pole = wp * (1.0f / wp_len);
  }
  // Reference (previous) bend plane normal.
  Vec3 n_knee = glm::cross(ab, bc) * (1.0f / (upper * lower));
  Vec3 n_pole(0.0f);
  const float se_len = glm::length(se);
  if (sp_len > tiny && se_len > tiny) {
    n_pole = glm::cross(sp, se) * (alpha / (sp_len * se_len));
  }
  if (glm::dot(n_knee, n_pole) < 0.0f) {
    if (glm::dot(n_knee, n_knee) < glm::dot(n_pole, n_pole)) {
      n_knee = -n_knee;
    } else {
      n_pole = -n_pole;
    }
  }
  Vec3 n_ref = n_knee + n_pole;
  if (!(glm::dot(n_ref, n_ref) > 1e-12f) && sp_len > tiny && se_len > tiny) {
    // Straight knee and the pole on the target line: the pole against the
    // posed leg is all that is left.
    n_ref = glm::cross(sp, se) * (1.0f / (sp_len * se_len));
  }
  const float n_ref_len2 = glm::dot(n_ref, n_ref);
  Vec3 v_ref = glm::cross(u, n_ref);
  float v_ref_len2 = glm::dot(v_ref, v_ref);
  if (!(n_ref_len2 > 1e-12f) || !(v_ref_len2 > 1e-6f * n_ref_len2)) {
    // No plane at all, or the target straight out of the bend plane: keep
    // the knee's side of the target line.
    v_ref = ab - u * glm::dot(ab, u);
    v_ref_len2 = glm::dot(v_ref, v_ref);
    if (!(v_ref_len2 > 1e-12f * upper * upper)) return any_perpendicular(u);
  }
  v_ref *= 1.0f / std::sqrt(v_ref_len2);
  if (alpha <= 0.0f) return v_ref;

  // The pole's plane counts fully while it is within 60 degrees of the
  // reference plane (|cos| >= 0.5) and fades out toward 90 degrees, on either
  // side; a pole plane past 90 degrees is the same plane with the knee on the
  // reference side. The blend never cancels out, and is continuous.
  const float c = glm::dot(v_pole, v_ref);
  const float y = std::min(1.0f, 2.0f * std::abs(c));
  const float w = alpha * y * y * (3.0f - 2.0f * y);
  const Vec3 v = v_pole * (c < 0.0f ? -w : w) + v_ref * (1.0f - w);
  return glm::normalize(v);
}

}  // namespace

Status TwoBoneIkJob::validate() const {
  if (start_correction == nullptr) {
    return invalid("start_correction is null; it must point to a Quat");
  }
  if (mid_correction == nullptr) {
    return invalid("mid_correction is null; it must point to a Quat");
  }
  GAIT_RETURN_IF_ERROR(check_transform("start", start));
  GAIT_RETURN_IF_ERROR(check_transform("mid", mid));
  GAIT_RETURN_IF_ERROR(check_transform("end", end));
  if (!is_finite(target)) {
    return invalid("target is not finite: " + str(target));
  }
  if (!is_finite(pole)) return invalid("pole is not finite: " + str(pole));
  if (!std::isfinite(soft_start)) {
    return invalid("soft_start is not finite: " + str(soft_start));
  }
  if (!std::isfinite(weight)) {
    return invalid("weight is not finite: " + str(weight));
  }
  if (soft_start < 0.0f || soft_start > 1.0f) {
    return {StatusCode::kOutOfRange,
            "TwoBoneIkJob: soft_start is " + str(soft_start) +
                "; expected a fraction of the reach in [0, 1]"};
  }
  if (weight < 0.0f || weight > 1.0f) {
    return {StatusCode::kOutOfRange, "TwoBoneIkJob: weight is " + str(weight) +
                                         "; expected a blend in [0, 1]"};
  }
  const float upper = glm::length(mid.translation - start.translation);
  if (!(upper >= kTwoBoneIkMinBoneLength)) {
    return invalid("upper bone (start " + str(start.translation) + " -> mid " +
                   str(mid.translation) + ") is " + str(upper) +
                   " m long; expected at least " +
                   str(kTwoBoneIkMinBoneLength) + " m");
  }
  const float lower = glm::length(end.translation - mid.translation);
  if (!(lower >= kTwoBoneIkMinBoneLength)) {
    return invalid("lower bone (mid " + str(mid.translation) + " -> end " +
                   str(end.translation) + ") is " + str(lower) +
                   " m long; expected at least " +
                   str(kTwoBoneIkMinBoneLength) + " m");
  }
  return Status::Ok();
}

Status TwoBoneIkJob::run() const {
  const Vec3 s = start.translation;
  const Vec3 ab = mid.translation - s;                // upper bone
  const Vec3 bc = end.translation - mid.translation;  // lower bone
  const float upper2 = glm::dot(ab, ab);
  const float lower2 = glm::dot(bc, bc);
  // validate() only when the fast checks fail: it builds the message.
  if (!passes_checks(*this, upper2, lower2)) {
    Status st = validate();
    if (!st.ok()) return st;
  }

  const float upper = std::sqrt(upper2);
  const float lower = std::sqrt(lower2);
  const float inv_upper = 1.0f / upper;
  const float inv_lower = 1.0f / lower;
  const float reach = upper + lower;
  const float min_reach = std::abs(upper - lower);
  const float tiny = 1e-6f * reach;

  // Direction to the target; at the hip, keep the posed hip->ankle direction.
  const Vec3 st = target - s;
  const Vec3 se = end.translation - s;
  const float dist = glm::length(st);
  Vec3 u;
  if (dist > tiny) {
    u = st * (1.0f / dist);
  } else {
    const float se_len = glm::length(se);
    u = se_len > tiny ? se * (1.0f / se_len) : ab * inv_upper;
  }

  // Soft IK: C1 at soft_from, tends to the full reach.
  float d = std::min(dist, reach);
  const float soft_from = soft_start * reach;
  const float band = reach - soft_from;
  if (band > 0.0f && dist > soft_from) {
    d = soft_from + band * (1.0f - std::exp((soft_from - dist) / band));
  }
  d = std::max(d, std::max(min_reach, tiny));

  // Knee on the circle of the two spheres: `along` u from the hip, `across`
  // along the bend direction (law of cosines, no trig).
  const float along = (upper2 - lower2 + d * d) / (2.0f * d);
  const float across = std::sqrt(std::max(0.0f, upper2 - along * along));
  const Vec3 v = bend_direction(u, ab, bc, upper, lower, se, pole - s, tiny);
  const Vec3 knee_offset = u * along + v * across;  // new knee - hip
  const Vec3 end_offset = u * d;                    // new ankle - hip

  // New thigh frame: bone direction, hinge (bend plane normal), third axis.
  const Vec3 xn = knee_offset * inv_upper;
  const Vec3 yn = glm::cross(v, u);  // unit: v is perpendicular to u
  const Vec3 zn = glm::cross(xn, yn);
  // Posed thigh frame. Its hinge axis is the posed knee's, with the sign
  // that twists the thigh least (a slightly hyperextended knee counts as
  // bent by a negative angle), while the knee is bent enough for that axis
  // to mean something; toward straight it fades into the least-twist axis
  // (the new hinge made perpendicular to the thigh). A nearly straight
  // knee's hinge is noise: taken whole below ~3 degrees it twisted the
  // thigh by up to 55 degrees in one tick as CesiumMan's leg passed
  // straight at heel strike.
  const Vec3 xo = ab * inv_upper;
  const Vec3 hinge = glm::cross(ab, bc);
  const float hinge_len = glm::length(hinge);
  Vec3 yo = yn - xo * glm::dot(xo, yn);
  {
    const float len = glm::length(yo);
    yo = len > 1e-6f ? yo * (1.0f / len) : any_perpendicular(xo);
  }
  const float knee_sin = hinge_len / (upper * lower);
  if (knee_sin > kStraightKneeSin) {
    Vec3 posed = hinge * (1.0f / hinge_len);
    if (glm::dot(posed, yn) < 0.0f) posed = -posed;
    const float x =
        std::min(1.0f, (knee_sin - kStraightKneeSin) / (kHingeTrustSin - kStraightKneeSin));
    // ... and while it lies near the new hinge: a posed hinge across the new
    // one (the knee bends in another plane than it was posed in) has no
    // sign that twists least, and taking either side flips the thigh by up
    // to half a turn as the two pass through square.
    const float a = std::min(1.0f, glm::dot(posed, yn) / kHingeAgreeCos);
    const float t = x * x * (3.0f - 2.0f * x) * a * a * (3.0f - 2.0f * a);  // smoothsteps
    const Vec3 y = yo * (1.0f - t) + posed * t;
    const float len = glm::length(y);
    if (len > 1e-6f) yo = y * (1.0f / len);
  }
  const Vec3 zo = glm::cross(xo, yo);

  // start: the rotation taking the posed frame to the new one.
  const glm::mat3 frame_new(xn, yn, zn);
  const glm::mat3 frame_old(xo, yo, zo);
  Quat cs =
      glm::normalize(glm::quat_cast(frame_new * glm::transpose(frame_old)));

  // mid: about the new hinge, from the shin as carried by start's correction
  // to the shin direction that puts the ankle on its goal.
  const Vec3 lo = bc * inv_lower;
  const Vec3 carried =
      xn * glm::dot(lo, xo) + yn * glm::dot(lo, yo) + zn * glm::dot(lo, zo);
  const Vec3 wanted = (end_offset - knee_offset) * inv_lower;
  Quat cm = rotation_about(yn, glm::dot(carried, wanted),
                           glm::dot(glm::cross(carried, wanted), yn));
  // Where the thigh's frame took the least-twist axis instead of the posed
  // hinge (a nearly straight knee), the carried shin leans off the new bend
  // plane by a fraction of a degree: the shortest turn that is left puts the
  // ankle on its goal.
  {
    const Vec3 got = cm * carried;
    const float c = glm::dot(got, wanted);
    const Vec3 axis = glm::cross(got, wanted);
    const float s_len = glm::length(axis);
    if (s_len > 1e-7f && c > 0.0f) cm = glm::normalize(rotation_about(axis / s_len, c, s_len) * cm);
  }

  // At full weight the corrections put the ankle at s + end_offset (to float
  // rounding, ~1e-7 m; the tests check it from the quaternions); a partial
  // weight is measured by applying the blended corrections.
  Vec3 achieved_offset = end_offset;
  if (weight < 1.0f) {
    const Quat identity(1.0f, 0.0f, 0.0f, 0.0f);
    cs = nlerp(identity, cs, weight);
    cm = nlerp(identity, cm, weight);
    achieved_offset = cs * ab + (cm * cs) * bc;
  }
  *start_correction = cs;
  *mid_correction = cm;
  if (residual != nullptr) *residual = glm::length(st - achieved_offset);
  if (reached != nullptr) *reached = dist >= min_reach && dist <= reach;
  return Status::Ok();
}

TwoBoneIkRotations two_bone_ik_rotations(const Quat& start_correction,
                                         const Quat& mid_correction,
                                         const Quat& start_parent_model,
                                         const Quat& start_model,
                                         const Quat& mid_parent_model,
                                         const Quat& mid_model) {
  TwoBoneIkRotations r;
  r.start_model = glm::normalize(start_correction * start_model);
  r.mid_model = glm::normalize(mid_correction * start_correction * mid_model);
  r.start_local =
      glm::normalize(glm::conjugate(start_parent_model) * r.start_model);
  // Joints between start and mid keep their locals, so they inherit start's
  // correction as it is.
  const Quat mid_parent_new = start_correction * mid_parent_model;
  r.mid_local = glm::normalize(glm::conjugate(mid_parent_new) * r.mid_model);
  return r;
}

Quat local_rotation_for_model(const Quat& parent_model,
                              const Quat& desired_model) {
  return glm::normalize(glm::conjugate(parent_model) * desired_model);
}

void apply_two_bone_ik(const Quat& start_correction, const Quat& mid_correction,
                       Transform& start, Transform& mid, Transform& end) {
  const Quat mid_total = mid_correction * start_correction;
  const Vec3 knee = start.translation +
                    start_correction * (mid.translation - start.translation);
  end.translation = knee + mid_total * (end.translation - mid.translation);
  mid.translation = knee;
  start.rotation = glm::normalize(start_correction * start.rotation);
  mid.rotation = glm::normalize(mid_total * mid.rotation);
  end.rotation = glm::normalize(mid_total * end.rotation);
}

}  // namespace gait
