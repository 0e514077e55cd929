// The closed loop of cycle analysis (cycle_steps.h): the chosen window's
// root trajectory and root-relative poses, the loop closed exactly, moved to
// the canonical frame and resampled to the target rate.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "cycle_steps.h"

namespace gait::cycle_steps {
namespace {

// The mean direction of angles[first, first + count) (rad).
float circular_mean(const std::vector<float>& angles, int first, int count) {
  double s = 0, c = 0;
  for (int i = first; i < first + count; ++i) {
    s += std::sin(angles[i]);
    c += std::cos(angles[i]);
  }
  return static_cast<float>(std::atan2(s, c));
}

// The window as a closed loop in its root's frame, before resampling.
struct Loop {
  std::vector<RootFrame> root;  // window frames 0..pw
  std::vector<Transform> rel;   // root-relative locals, (pw + 1) * joints
};

// Root trajectory and root-relative locals for window frames 0..pw; the
// residual between frame pw and frame 0 spread over the cycle; the root
// moved to start at the origin and walk along +Z.
Loop root_relative_loop(const Character& ch, const SourceTake& take, const CycleWindow& window) {
  const Skeleton& s = *take.skeleton;
  const LegMap& legs = *take.legs;
  const int f_count = take.frames, j_count = take.joints, first = take.first;
  const int best_a = window.start, pw = window.length;
  const bool derived = take.root_motion_derived;
  const std::vector<float>& yaw = take.yaw;
  using Mode = CycleWindow::Mode;
  const Mode mode = window.mode;
  auto P = [&take](int f, int joint) -> const Vec3& { return take.pos(f, joint); };
  const float root_yaw = circular_mean(yaw, best_a, std::min(pw, f_count - best_a));
  std::vector<RootFrame> root(pw + 1);
  std::vector<Transform> rel(static_cast<size_t>(pw + 1) * j_count);
  for (int k = 0; k <= pw; ++k) {
    const bool synth = mode == Mode::kWrap && k == pw;
    const int f = synth ? 0 : best_a + k;
    if (!synth) {
      const Vec3 h = P(f, legs.hips);
      root[k] = {h.x, h.z, root_yaw};
    } else {
      // The loop's frame N: extrapolate the root by one frame step.
      const RootFrame& a = root[pw - 1];
      const RootFrame& b = root[pw - 2];
      root[k] = {2 * a.x - b.x, 2 * a.z - b.z, root_yaw};
    }
    // The synthetic frame N is frame 0's pose: relative to frame 0's root
    // (its own root is frame 0's moved by one stride, as is the pose).
    const Transform inv_root = inverse((synth ? root[0] : root[k]).to_transform());
    const auto src = ch.clip.frame(first + f);
    for (int joint = 0; joint < j_count; ++joint) {
      Transform t = src[joint];
      if (s.parents[joint] == kNoJoint) {
        if (derived) {
          // Root motion derived from the stance feet is a world offset
          // on each root joint.
          const Vec3& moved = P(f, joint);
          t.translation = moved;
        }
        t = inv_root * t;
      }
      rel[static_cast<size_t>(k) * j_count + joint] = t;
    }
  }
  // Close the loop: spread the residual between frame pw and frame 0.
  for (int joint = 0; joint < j_count; ++joint) {
    const Transform& t0 = rel[joint];
    const Transform& tn = rel[static_cast<size_t>(pw) * j_count + joint];
    const Quat dq = t0.rotation * glm::inverse(tn.rotation);
    const Vec3 dtv = t0.translation - tn.translation;
    const Vec3 dsc = t0.scale - tn.scale;
    for (int k = 1; k <= pw; ++k) {
      const float w = static_cast<float>(k) / pw;
      Transform& t = rel[static_cast<size_t>(k) * j_count + joint];
      t.rotation = glm::normalize(nlerp(Quat(1, 0, 0, 0), dq, w) * t.rotation);
      t.translation += dtv * w;
      t.scale += dsc * w;
    }
  }
  // Canonical frame: start at the origin, walk along +Z.
  {
    const float dx = root[pw].x - root[0].x, dz = root[pw].z - root[0].z;
    const float alpha = std::atan2(dx, dz);
    const float x0 = root[0].x, z0 = root[0].z;
    for (RootFrame& r : root) {
      const Vec2 v = rotate_xz(Vec2(r.x - x0, r.z - z0), -alpha);
      r = {v.x, v.y, wrap_angle(r.yaw - alpha)};
    }
  }
  return {std::move(root), std::move(rel)};
}

}  // namespace

Cycle close_cycle(const Character& ch, const SourceTake& take, const CycleWindow& window,
                  float target_fps) {
  const int j_count = take.joints, pw = window.length;
  const Loop loop = root_relative_loop(ch, take, window);
  const std::vector<RootFrame>& root = loop.root;
  const std::vector<Transform>& rel = loop.rel;

  // Resample to about target_fps.
  const float duration = pw / take.fps;
  const int n = std::max(8, static_cast<int>(std::lround(duration * target_fps)));
  Cycle c;
  c.skeleton = *take.skeleton;
  c.legs = *take.legs;
  c.frame_count = n;
  c.fps = n / duration;
  c.locals.resize(static_cast<size_t>(n) * j_count);
  c.root.resize(n + 1);
  for (int k = 0; k <= n; ++k) {
    const float u = static_cast<float>(k) * pw / n;
    const int i0 = std::min(static_cast<int>(u), pw - 1);
    const float t = u - i0;
    c.root[k] = {root[i0].x + (root[i0 + 1].x - root[i0].x) * t,
                 root[i0].z + (root[i0 + 1].z - root[i0].z) * t, root[i0].yaw};
    if (k == n) break;
    for (int joint = 0; joint < j_count; ++joint)
      c.locals[static_cast<size_t>(k) * j_count + joint] =
          lerp(rel[static_cast<size_t>(i0) * j_count + joint],
               rel[static_cast<size_t>(i0 + 1) * j_count + joint], t);
  }
  c.root[n] = root[pw];
  return c;
}

}  // namespace gait::cycle_steps
