// Math vocabulary: GLM aliases, rigid transforms and yaw helpers.
// Conventions (docs/architecture.md): metres, seconds, radians; Y up, right-handed;
// yaw about +Y; a yaw of 0 faces +Z. glm::quat's constructor is (w, x, y, z).
#pragma once

#include <cmath>

#define GLM_FORCE_XYZW_ONLY
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace gait {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Quat = glm::quat;
using Mat4 = glm::mat4;

inline constexpr float kPi = 3.14159265358979323846f;

// Translation, rotation, scale; applied as T * R * S.
struct Transform {
  Vec3 translation{0.0f};
  Quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  Vec3 scale{1.0f};

  static Transform identity() { return {}; }
};

// a * b: b expressed in a's frame (exact for uniform scale).
inline Transform operator*(const Transform& a, const Transform& b) {
  Transform r;
  r.translation = a.translation + a.rotation * (a.scale * b.translation);
  r.rotation = a.rotation * b.rotation;
  r.scale = a.scale * b.scale;
  return r;
}

inline Transform inverse(const Transform& a) {
  Transform r;
  r.rotation = glm::conjugate(a.rotation);
  r.scale = 1.0f / a.scale;
  r.translation = r.rotation * (-a.translation) * r.scale;
  return r;
}

inline Vec3 transform_point(const Transform& a, const Vec3& p) {
  return a.translation + a.rotation * (a.scale * p);
}

inline Mat4 to_mat4(const Transform& a) {
  Mat4 m = glm::mat4_cast(a.rotation);
  m[0] *= a.scale.x;
  m[1] *= a.scale.y;
  m[2] *= a.scale.z;
  m[3] = Vec4(a.translation, 1.0f);
  return m;
}

// Normalized lerp along the shortest arc; cheap and stable for the small
// steps between neighbouring frames.
inline Quat nlerp(const Quat& a, const Quat& b, float t) {
  const float sign = glm::dot(a, b) < 0.0f ? -1.0f : 1.0f;
  Quat q(a.w + (sign * b.w - a.w) * t, a.x + (sign * b.x - a.x) * t,
         a.y + (sign * b.y - a.y) * t, a.z + (sign * b.z - a.z) * t);
  return glm::normalize(q);
}

inline Transform lerp(const Transform& a, const Transform& b, float t) {
  return {a.translation + (b.translation - a.translation) * t,
          nlerp(a.rotation, b.rotation, t), a.scale + (b.scale - a.scale) * t};
}

inline Quat yaw_rotation(float yaw) {
  return glm::angleAxis(yaw, Vec3(0.0f, 1.0f, 0.0f));
}

// Heading of a rotation: the yaw of its +Z axis projected on the ground.
inline float yaw_of(const Quat& q) {
  const Vec3 f = q * Vec3(0.0f, 0.0f, 1.0f);
  return std::atan2(f.x, f.z);
}

// Wraps an angle to (-pi, pi].
// Angles already in range (nearly all of them, in the run time's hot loops)
// skip std::fmod, which is exact and so returns them unchanged: the result is
// bit-identical either way.
inline float wrap_angle(float a) {
  a += kPi;
  if (!(a > 0.0f && a < 2.0f * kPi)) {
    a = std::fmod(a, 2.0f * kPi);
    if (a <= 0.0f) a += 2.0f * kPi;
  }
  return a - kPi;
}

// std::fmod(u, n) for n > 0, bit-identical (fmod is exact, and so is u - n
// for u in [n, 2n)), without the library call for the phases the run time
// passes: already in (-n, n), or at most one cycle ahead. NaN and infinity
// take std::fmod too.
inline float fmod_frames(float u, float n) {
  if (std::abs(u) < n) return u;
  if (u >= n && u < 2.0f * n) return u - n;
  return std::fmod(u, n);
}

// A frame position u brought onto the cycle of n > 0 frames: in [0, n]
// (n itself for a u a hair below 0, where -tiny + n rounds to n).
inline float wrap_frames(float u, float n) {
  float w = fmod_frames(u, n);
  if (w < 0.0f) w += n;
  return w;
}

// Frames from `from` forward to `to` on a circle of n > 0 frames.
inline float circular_span(float from, float to, float n) { return wrap_frames(to - from, n); }

// Rotates a ground-plane vector (x, z) by a yaw about +Y.
inline Vec2 rotate_xz(const Vec2& v, float yaw) {
  const float c = std::cos(yaw), s = std::sin(yaw);
  // Rotation about +Y maps +Z (0,1) to (sin, cos).
  return {c * v.x + s * v.y, -s * v.x + c * v.y};
}

inline bool is_finite(float v) { return std::isfinite(v); }
inline bool is_finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The root of the character on the ground: position (x, z) and facing yaw.
struct RootFrame {
  float x = 0.0f;
  float z = 0.0f;
  float yaw = 0.0f;

  Transform to_transform() const {
    Transform t;
    t.translation = Vec3(x, 0.0f, z);
    t.rotation = yaw_rotation(yaw);
    return t;
  }
};

}  // namespace gait
