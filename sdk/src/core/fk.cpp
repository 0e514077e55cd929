#include "gait/core/fk.h"

#include "gait/core/pose.h"

namespace gait {

void local_to_model_unchecked(std::span<const int> parents,
                              std::span<const Transform> local,
                              std::span<Transform> model) {
  const size_t n = parents.size();
  for (size_t i = 0; i < n; ++i) {
    const int p = parents[i];
    model[i] = p == kNoJoint ? local[i] : model[p] * local[i];
  }
}

Status local_to_model(const Skeleton& skeleton,
                      std::span<const Transform> local,
                      std::span<Transform> model) {
  const size_t n = static_cast<size_t>(skeleton.joint_count());
  if (local.size() != n || model.size() != n)
    return {StatusCode::kInvalidArgument,
            "FK needs " + std::to_string(n) + " local and model transforms, got " +
                std::to_string(local.size()) + " and " +
                std::to_string(model.size())};
  if (skeleton.parents.size() != n)
    return {StatusCode::kInvalidArgument, "skeleton parents size mismatch"};
  local_to_model_unchecked(skeleton.parents, local, model);
  return Status::Ok();
}

Status local_to_model(const Skeleton& skeleton,
                      std::span<const Transform> local, std::span<Mat4> model) {
  const size_t n = static_cast<size_t>(skeleton.joint_count());
  if (local.size() != n || model.size() != n)
    return {StatusCode::kInvalidArgument,
            "FK needs " + std::to_string(n) + " local transforms and matrices"};
  for (size_t i = 0; i < n; ++i) {
    const int p = skeleton.parents[i];
    const Mat4 m = to_mat4(local[i]);
    model[i] = p == kNoJoint ? m : model[p] * m;
  }
  return Status::Ok();
}

Pose Pose::rest(const Skeleton& skeleton) {
  Pose pose(skeleton.joint_count());
  pose.local = skeleton.rest;
  local_to_model_unchecked(skeleton.parents, pose.local, pose.model);
  return pose;
}

}  // namespace gait
