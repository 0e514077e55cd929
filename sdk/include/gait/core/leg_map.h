// LegMap: which joints are the hips and, per side, the leg chain.
#pragma once

#include "gait/core/skeleton.h"
#include "gait/core/status.h"

namespace gait {

enum class Side : int { kLeft = 0, kRight = 1 };
inline constexpr int kSideCount = 2;
inline const char* side_name(Side s) {
  return s == Side::kLeft ? "left" : "right";
}

struct LegJoints {
  int upper = kNoJoint;  // thigh: the hip joint of this leg
  int lower = kNoJoint;  // shin: the knee
  int foot = kNoJoint;   // the ankle
  int toe = kNoJoint;    // optional: the ball of the foot (kNoJoint if absent)
};

struct LegMap {
  int hips = kNoJoint;  // pelvis; its ground projection is the root
  LegJoints legs[kSideCount];

  const LegJoints& leg(Side s) const { return legs[static_cast<int>(s)]; }
  // Indices are in range, each chain is parent-linked
  // (upper above lower above foot above toe) and lies below the hips.
  Status validate(const Skeleton& skeleton) const;
};

}  // namespace gait
