// Skeleton: joint names, parents (topologically ordered) and rest transforms.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gait/core/math.h"
#include "gait/core/status.h"

namespace gait {

inline constexpr int kNoJoint = -1;

struct Skeleton {
  std::vector<std::string> names;
  // parents[i] < i, or kNoJoint for a root.
  std::vector<int> parents;
  // Local rest (bind) transform of each joint relative to its parent.
  std::vector<Transform> rest;

  int joint_count() const { return static_cast<int>(names.size()); }
  // Index of the joint with this exact name, or kNoJoint.
  int find(std::string_view name) const;
  // True when `joint` is `ancestor` or lies below it.
  bool is_descendant(int joint, int ancestor) const;
  // Sizes agree, parents precede children, names are unique and non-empty,
  // rest transforms are finite.
  Status validate() const;
};

}  // namespace gait
