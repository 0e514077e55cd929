// Finds the hips and leg chains of a skeleton from its joint names.
#pragma once

#include <string>

#include "gait/core/leg_map.h"
#include "gait/core/skeleton.h"
#include "gait/core/status.h"

namespace gait {

// Joint names that override detection; empty fields are detected.
struct LegMapNames {
  std::string hips;
  std::string upper[kSideCount];  // indexed by Side (left, right)
  std::string lower[kSideCount];
  std::string foot[kSideCount];
  std::string toe[kSideCount];
};

// Parses "hips=Hips,left=LeftUpLeg:LeftLeg:LeftFoot[:LeftToe],right=..." —
// the form of the command line's --legs option.
Result<LegMapNames> parse_leg_map_names(const std::string& spec);

// Detects the leg map for the naming schemes of CMU/Mixamo
// (LeftUpLeg/LeftLeg/LeftFoot/LeftToeBase, with or without a "prefix:"),
// Daz (lThigh/lShin/lFoot), Blender/Rigify (DEF-thigh.L/DEF-shin.L/DEF-foot.L/
// DEF-toe.L, thigh.L, UpperLeg.L/LowerLeg.L/Foot.L), Unreal (thigh_l/calf_l/
// foot_l/ball_l) and CesiumMan (leg_joint_L_1/_2/_3/_5). The hips default to
// the closest common ancestor of the two upper legs. On failure the message
// lists the joints that were found and what was needed.
Result<LegMap> detect_leg_map(const Skeleton& skeleton,
                              const LegMapNames& overrides = {});

}  // namespace gait
