#include "gait/runtime/deformation.h"

#include <cmath>

namespace gait {

bool DeformParams::is_finite() const {
  return std::isfinite(turn) && std::isfinite(stride) && std::isfinite(facing) &&
         std::isfinite(cadence);
}

RootFrame sample_root(const Cycle& c, float u) {
  const int n = c.frame_count;
  if (!(u > 0.0f)) return c.root[0];
  if (u >= static_cast<float>(n)) return c.root[n];
  const int i = static_cast<int>(u);
  const float t = u - i;
  const RootFrame& a = c.root[i];
  const RootFrame& b = c.root[i + 1];
  return {a.x + (b.x - a.x) * t, a.z + (b.z - a.z) * t,
          a.yaw + wrap_angle(b.yaw - a.yaw) * t};
}

namespace {

// One step inside a single cycle: 0 <= u0 <= u1 <= N.
void advance_within(const Cycle& c, const DeformParams& p, float u0, float u1,
                    PathState* path) {
  const RootFrame a = sample_root(c, u0);
  const RootFrame b = sample_root(c, u1);
  const float dh = p.turn * (u1 - u0) / c.frame_count;
  const Vec2 d = rotate_xz(Vec2(b.x - a.x, b.z - a.z), path->heading + 0.5f * dh);
  path->position += p.stride * d;
  path->heading += dh;
}

}  // namespace

void advance_path(const Cycle& c, const DeformParams& p, float u0, float u1,
                  PathState* path) {
  const float n = static_cast<float>(c.frame_count);
  if (!(u1 > u0)) return;
  // Bring u0 into [0, N).
  const float q = u0 / n;
  const float base = q >= 0.0f && q < 1.0f ? 0.0f : std::floor(q) * n;  // = floor(q) * n
  u0 -= base;
  u1 -= base;
  while (u1 > n) {
    advance_within(c, p, u0, n, path);
    u0 = 0.0f;
    u1 -= n;
  }
  advance_within(c, p, u0, u1, path);
  path->heading = wrap_angle(path->heading);
}

Transform root_transform(const Cycle& c, const DeformParams& p, const PathState& path,
                         float u) {
  const float n = static_cast<float>(c.frame_count);
  u = wrap_frames(u, n);
  const RootFrame r = sample_root(c, u);
  Transform t;
  t.translation = Vec3(path.position.x, 0.0f, path.position.y);
  t.rotation = yaw_rotation(path.heading + r.yaw + p.facing);
  return t;
}

}  // namespace gait
