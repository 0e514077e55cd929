// Cycle: one self-concatenating walk cycle, analysed and ready to deform.
// Part of the immutable MotionAsset; produced offline by analyze_cycle().
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "gait/core/leg_map.h"
#include "gait/core/math.h"
#include "gait/core/skeleton.h"

namespace gait {

// The paper's four foot phases.
enum class FootPhase : uint8_t {
  kFlying = 0,      // swing: the foot follows the (deformed) animation
  kLanding = 1,     // first part of contact, the foot still settles
  kSupporting = 2,  // planted: locked in world space
  kDeparting = 3,   // last part of contact, the heel rises
};
inline constexpr int kFootPhaseCount = 4;
const char* foot_phase_name(FootPhase phase);  // "Flying", "Landing", ...

struct Cycle {
  Skeleton skeleton;
  LegMap legs;
  float fps = 30.0f;  // [1, 1000] (validate())
  int frame_count = 0;  // N; frame N is frame 0 of the next cycle
  // N * joint_count locals, frame-major. The skeleton's root joints are
  // expressed relative to the root frame T(root[i]) of their frame, so a pose
  // in "root space" is independent of where the character stands.
  std::vector<Transform> locals;
  // N + 1 root frames rho_i = {x_i, z_i, theta_i}; root[0] is at the origin,
  // root[N] is where the next cycle starts. The neutral cycle walks along +Z.
  std::vector<RootFrame> root;
  // N phases per foot, indexed by Side.
  std::vector<FootPhase> phases[kSideCount];
  // The walk plays backward (reversed()): a foot's Landing puts its toe
  // down first and its Departing lifts it from the heel, the other way
  // round from a forward walk. Derived, never stored in an asset file.
  bool backward = false;

  int joint_count() const { return skeleton.joint_count(); }
  float duration() const { return frame_count / fps; }  // seconds
  std::span<const Transform> frame(int i) const {
    return {locals.data() + static_cast<size_t>(i) * joint_count(),
            static_cast<size_t>(joint_count())};
  }
  FootPhase phase(Side s, int frame) const {
    return phases[static_cast<int>(s)][frame];
  }
  // Stride length of the neutral cycle (m): |root[N] - root[0]|.
  float cycle_length() const;
  Status validate() const;
};

// The cycle played backward, as a cycle of its own: its frame j is frame
// (N - j) mod N of `forward`, and the root trajectory is traced back and
// turned half round (yaw + pi), so that it walks along +Z with the body
// facing -Z: the whole body at each frame is the forward one moved rigidly.
// A foot's phases run backward too, with Landing and Departing exchanged:
// backward, a foot touches down on its toe and leaves from its heel.
Cycle reversed(const Cycle& forward);

}  // namespace gait
