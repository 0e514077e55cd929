// Pose: one skeleton's joint transforms, local and model space.
#pragma once

#include <vector>

#include "gait/core/math.h"
#include "gait/core/skeleton.h"

namespace gait {

struct Pose {
  std::vector<Transform> local;
  std::vector<Transform> model;

  explicit Pose(int joint_count = 0)
      : local(static_cast<size_t>(joint_count)),
        model(static_cast<size_t>(joint_count)) {}
  int joint_count() const { return static_cast<int>(local.size()); }
  // Rest pose of a skeleton, with model space filled.
  static Pose rest(const Skeleton& skeleton);
};

}  // namespace gait
