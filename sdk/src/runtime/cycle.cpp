#include "gait/runtime/cycle.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

namespace gait {

const char* foot_phase_name(FootPhase phase) {
  switch (phase) {
    case FootPhase::kFlying: return "Flying";
    case FootPhase::kLanding: return "Landing";
    case FootPhase::kSupporting: return "Supporting";
    case FootPhase::kDeparting: return "Departing";
  }
  return "Unknown";
}

float Cycle::cycle_length() const {
  if (root.size() < 2) return 0.0f;
  const RootFrame& a = root.front();
  const RootFrame& b = root.back();
  return std::hypot(b.x - a.x, b.z - a.z);
}

Status Cycle::validate() const {
  GAIT_RETURN_IF_ERROR(skeleton.validate());
  GAIT_RETURN_IF_ERROR(legs.validate(skeleton));
  // Bounded both ways: a huge fps would make a tick advance the cycle by
  // more frames than advance_path can count, and a tiny one (2.2e-38) makes
  // the cycle's duration frame_count / fps overflow to infinity and the turn
  // per cycle NaN (infinity x 0).
  if (!(fps >= 1.0f) || !(fps <= 1000.0f))
    return {StatusCode::kInvalidArgument, "cycle fps must be in [1, 1000]"};
  if (frame_count < 4)
    return {StatusCode::kInvalidArgument,
            "cycle needs at least 4 frames, has " + std::to_string(frame_count)};
  if (locals.size() != static_cast<size_t>(frame_count) * joint_count())
    return {StatusCode::kInvalidArgument, "cycle locals size mismatch"};
  if (root.size() != static_cast<size_t>(frame_count) + 1)
    return {StatusCode::kInvalidArgument, "cycle needs N + 1 root frames"};
  for (const auto& p : phases)
    if (p.size() != static_cast<size_t>(frame_count))
      return {StatusCode::kInvalidArgument, "cycle needs N phases per foot"};
  for (const RootFrame& r : root)  // bounded: a huge finite root would overflow the IK
    if (!(std::abs(r.x) <= 1e4f) || !(std::abs(r.z) <= 1e4f) || !std::isfinite(r.yaw))
      return {StatusCode::kInvalidArgument, "cycle root trajectory is not finite or beyond 10 km"};
  return Status::Ok();
}

Cycle reversed(const Cycle& f) {
  Cycle r;
  r.skeleton = f.skeleton;
  r.legs = f.legs;
  r.fps = f.fps;
  r.backward = !f.backward;
  const int n = f.frame_count;
  r.frame_count = n;
  if (n <= 0 || f.root.size() != static_cast<size_t>(n) + 1) return r;  // validate() says why
  const size_t j = static_cast<size_t>(f.joint_count());
  if (f.locals.size() == static_cast<size_t>(n) * j) {
    r.locals.resize(f.locals.size());
    for (int i = 0; i < n; ++i) {
      const auto src = f.frame((n - i) % n);
      std::copy(src.begin(), src.end(), r.locals.begin() + static_cast<std::ptrdiff_t>(i * j));
    }
  }
  // rho'_i = R_pi (rho_{N-i} - rho_N): root'[0] is at the origin, and the
  // step from i to i + 1 is the forward step from N - i - 1 to N - i.
  const RootFrame& end = f.root[static_cast<size_t>(n)];
  r.root.resize(f.root.size());
  for (int i = 0; i <= n; ++i) {
    const RootFrame& a = f.root[static_cast<size_t>(n - i)];
    r.root[static_cast<size_t>(i)] = {end.x - a.x, end.z - a.z, wrap_angle(a.yaw + kPi)};
  }
  auto swap = [](FootPhase p) {
    return p == FootPhase::kLanding     ? FootPhase::kDeparting
           : p == FootPhase::kDeparting ? FootPhase::kLanding
                                        : p;
  };
  for (int s = 0; s < kSideCount; ++s) {
    if (f.phases[s].size() != static_cast<size_t>(n)) continue;
    r.phases[s].resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)  // a phase labels a frame, as the locals do
      r.phases[s][static_cast<size_t>(i)] = swap(f.phases[s][static_cast<size_t>((n - i) % n)]);
  }
  return r;
}

}  // namespace gait
