// The paper's deformations of the root trajectory, plus cadence
// (docs/concepts.md, "The deformations"), as pure functions of the cycle and the parameters.
#pragma once

#include "gait/core/math.h"
#include "gait/runtime/cycle.h"

namespace gait {

// p = (turn, stride, facing, cadence).
struct DeformParams {
  float turn = 0.0f;     // phi_t: path rotation per cycle (rad); + turns left (about +Y)
  float stride = 1.0f;   // s: scale of the per-frame root displacement (>= 0)
  float facing = 0.0f;   // phi_o: body yaw offset from the path (rad)
  float cadence = 1.0f;  // c: playback rate; speed = s * c * v0

  bool is_finite() const;
};

// Where the path is: the projected hips on the ground and the direction the
// path heads (the source cycle walks along +Z, so heading 0 = +Z).
struct PathState {
  Vec2 position{0.0f};  // (x, z), metres
  float heading = 0.0f; // rad, about +Y
};

// The source root trajectory at fractional frame u in [0, N] (linear).
RootFrame sample_root(const Cycle& cycle, float u);

// Moves the path from phase u0 to u1 (frames; u1 >= u0; u1 may run past N,
// which continues into the next cycle). The displacement of each step is
// scaled by `stride` and rotated by the path heading at the step's midpoint;
// the heading grows by turn * (u1 - u0) / N, so one cycle turns the path by
// `turn` along a curve, not a kink.
void advance_path(const Cycle& cycle, const DeformParams& p, float u0, float u1,
                  PathState* path);

// World transform of the root frame T(rho'(u)): the path position, yawed by
// heading + theta(u) + facing. Root-space poses of the cycle are placed in
// the world by this transform.
Transform root_transform(const Cycle& cycle, const DeformParams& p,
                         const PathState& path, float u);

// Seconds one cycle lasts at cadence c.
inline float cycle_seconds(const Cycle& cycle, float cadence) {
  return cycle.duration() / cadence;
}

}  // namespace gait
