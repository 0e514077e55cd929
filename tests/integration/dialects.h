// The joint-naming dialects the tests rename the shared clips into, and the
// renaming itself (hips and leg roles by dialect, other joints by pattern).
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "gait/core/leg_map.h"
#include "gait/core/skeleton.h"

namespace gait::test {

// A naming dialect: the names of the hips and of each leg role, and how the
// other joints are called.
struct Dialect {
  const char* name;
  const char* hips;
  const char* role[kSideCount][4];  // upper, lower, foot, toe; [0] left
  const char* other;                // printf pattern with the joint index; nullptr = keep
};

inline const std::vector<Dialect>& dialects() {
  static const std::vector<Dialect> kDialects = {
      {"3dsmax", "Hips",
       {{"LeftHip", "LeftKnee", "LeftAnkle", "LeftToe"},
        {"RightHip", "RightKnee", "RightAnkle", "RightToe"}},
       nullptr},
      {"unreal", "pelvis",
       {{"thigh_l", "calf_l", "foot_l", "ball_l"}, {"thigh_r", "calf_r", "foot_r", "ball_r"}},
       "joint_%02d"},
      {"asf_amc", "root",
       {{"lfemur", "ltibia", "lfoot", "ltoes"}, {"rfemur", "rtibia", "rfoot", "rtoes"}},
       "seg%02d"},
      {"vrm", "J_Bip_C_Hips",
       {{"J_Bip_L_UpperLeg", "J_Bip_L_LowerLeg", "J_Bip_L_Foot", "J_Bip_L_ToeBase"},
        {"J_Bip_R_UpperLeg", "J_Bip_R_LowerLeg", "J_Bip_R_Foot", "J_Bip_R_ToeBase"}},
       "J_Sec_%02d"},
      {"mixamo", "mixamorig:Hips",
       {{"mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot", "mixamorig:LeftToeBase"},
        {"mixamorig:RightUpLeg", "mixamorig:RightLeg", "mixamorig:RightFoot",
         "mixamorig:RightToeBase"}},
       "mixamorig:Joint%02d"},
      {"numbered", nullptr, {{}, {}}, "bone_%03d"},
  };
  return kDialects;
}

// New names for every joint of `s` in dialect `d`, given its legs. A BVH End
// Site ("<parent>_End") follows its parent's new name, as the importer does.
inline std::map<std::string, std::string> rename_map(const Skeleton& s, const LegMap& legs,
                                              const Dialect& d) {
  std::map<int, std::string> by_joint;
  if (d.hips) by_joint[legs.hips] = d.hips;
  for (int side = 0; side < kSideCount; ++side) {
    const LegJoints& l = legs.legs[side];
    const int joints[4] = {l.upper, l.lower, l.foot, l.toe};
    for (int r = 0; r < 4; ++r)
      if (joints[r] != kNoJoint && d.role[side][r]) by_joint[joints[r]] = d.role[side][r];
  }
  std::map<std::string, std::string> out;
  for (int j = 0; j < s.joint_count(); ++j) {
    std::string name = s.names[j];
    if (auto it = by_joint.find(j); it != by_joint.end()) {
      name = it->second;
    } else if (d.other) {
      char buf[64];
      std::snprintf(buf, sizeof buf, d.other, j);
      name = buf;
    }
    out[s.names[j]] = name;
  }
  return out;
}

}  // namespace gait::test
