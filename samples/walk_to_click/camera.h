// Orbit camera of the walk_to_click sample: yaw/pitch/distance around a
// target point, a perspective projection, and picking on the ground plane.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>

#include "gait/core/math.h"

namespace gait::sample {

struct OrbitCamera {
  Vec3 target{0.0f, 0.6f, 0.0f};  // point looked at (m)
  float yaw = 0.55f;              // rad about +Y; 0 looks from +Z toward -Z
  float pitch = 0.72f;            // rad above the ground plane
  float distance = 9.0f;          // m from the target
  float fov_y = 0.7854f;          // rad (45 degrees)
  float near_plane = 0.05f;       // m
  float far_plane = 200.0f;       // m
  // Horizontal lens shift in normalized device units: the target is drawn
  // this far right of the window's centre (the middle of the part the
  // panel leaves free).
  float shift_x = 0.0f;

  Vec3 eye() const {
    const float c = std::cos(pitch);
    return target + distance * Vec3(c * std::sin(yaw), std::sin(pitch), c * std::cos(yaw));
  }
  Mat4 view() const { return glm::lookAt(eye(), target, Vec3(0.0f, 1.0f, 0.0f)); }
  Mat4 projection(float aspect) const {
    return glm::translate(Mat4(1.0f), Vec3(shift_x, 0.0f, 0.0f)) *
           glm::perspective(fov_y, aspect, near_plane, far_plane);
  }
  Mat4 view_projection(float aspect) const { return projection(aspect) * view(); }

  void orbit(float d_yaw, float d_pitch) {
    yaw = wrap_angle(yaw + d_yaw);
    pitch = std::clamp(pitch + d_pitch, 0.05f, 1.5f);
  }
  void zoom(float factor) { distance = std::clamp(distance * factor, 1.0f, 80.0f); }
  // Moves the target in the ground plane by a screen-space drag (pixels)
  // of a window `height` pixels tall, so the ground follows the cursor.
  void pan(float dx_px, float dy_px, float height) {
    const float m_per_px = 2.0f * distance * std::tan(0.5f * fov_y) / std::max(height, 1.0f);
    const Vec3 right(std::cos(yaw), 0.0f, -std::sin(yaw));
    const Vec3 forward(-std::sin(yaw), 0.0f, -std::cos(yaw));
    target += (-dx_px * right + dy_px * forward) * m_per_px;
  }

  // Where the ray under window pixel (x, y) (origin top-left, window
  // coordinates) meets the ground plane y = 0, or nothing when it points
  // at the sky.
  std::optional<Vec2> pick_ground(float x, float y, float width, float height) const {
    const Mat4 inv = glm::inverse(view_projection(width / std::max(height, 1.0f)));
    const float nx = 2.0f * x / width - 1.0f;
    const float ny = 1.0f - 2.0f * y / height;
    Vec4 a = inv * Vec4(nx, ny, -1.0f, 1.0f);
    Vec4 b = inv * Vec4(nx, ny, 1.0f, 1.0f);
    const Vec3 p0 = Vec3(a) / a.w;
    const Vec3 p1 = Vec3(b) / b.w;
    const Vec3 d = p1 - p0;
    if (d.y > -1e-6f) return std::nullopt;
    const float t = -p0.y / d.y;
    const Vec3 hit = p0 + t * d;
    return Vec2(hit.x, hit.z);
  }
  // Window pixel (origin top-left) of a world point; nothing behind the eye.
  std::optional<Vec2> project(const Vec3& p, float width, float height) const {
    const Vec4 c = view_projection(width / std::max(height, 1.0f)) * Vec4(p, 1.0f);
    if (c.w <= 1e-6f) return std::nullopt;
    return Vec2((c.x / c.w * 0.5f + 0.5f) * width, (0.5f - c.y / c.w * 0.5f) * height);
  }
};

}  // namespace gait::sample
