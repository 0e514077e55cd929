// Forward kinematics: local joint transforms to model space.
#pragma once

#include <span>

#include "gait/core/math.h"
#include "gait/core/skeleton.h"
#include "gait/core/status.h"

namespace gait {

// model[i] = model[parent[i]] * local[i] (roots: model = local).
// Both spans hold skeleton.joint_count(); they may not alias.
Status local_to_model(const Skeleton& skeleton,
                      std::span<const Transform> local,
                      std::span<Transform> model);

// Same, without checks, for hot loops whose sizes are already validated.
void local_to_model_unchecked(std::span<const int> parents,
                              std::span<const Transform> local,
                              std::span<Transform> model);

// Model-space 4x4 matrices (column-major, glTF layout).
Status local_to_model(const Skeleton& skeleton,
                      std::span<const Transform> local, std::span<Mat4> model);

}  // namespace gait
