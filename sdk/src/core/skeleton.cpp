#include "gait/core/skeleton.h"

#include <unordered_set>

namespace gait {

int Skeleton::find(std::string_view name) const {
  for (int i = 0; i < joint_count(); ++i)
    if (names[i] == name) return i;
  return kNoJoint;
}

bool Skeleton::is_descendant(int joint, int ancestor) const {
  while (joint != kNoJoint) {
    if (joint == ancestor) return true;
    joint = parents[joint];
  }
  return false;
}

Status Skeleton::validate() const {
  if (names.empty())
    return {StatusCode::kInvalidArgument, "skeleton has no joints"};
  if (parents.size() != names.size() || rest.size() != names.size())
    return {StatusCode::kInvalidArgument,
            "skeleton arrays disagree: " + std::to_string(names.size()) +
                " names, " + std::to_string(parents.size()) + " parents, " +
                std::to_string(rest.size()) + " rest transforms"};
  std::unordered_set<std::string_view> seen;
  for (int i = 0; i < joint_count(); ++i) {
    if (names[i].empty())
      return {StatusCode::kInvalidArgument,
              "joint " + std::to_string(i) + " has an empty name"};
    if (!seen.insert(names[i]).second)
      return {StatusCode::kInvalidArgument,
              "joint name '" + names[i] + "' is used twice"};
    if (parents[i] != kNoJoint && (parents[i] < 0 || parents[i] >= i))
      return {StatusCode::kInvalidArgument,
              "joint '" + names[i] + "' has parent " +
                  std::to_string(parents[i]) +
                  "; parents must come before their children"};
    const Transform& t = rest[i];
    if (!is_finite(t.translation) || !is_finite(t.scale) ||
        !std::isfinite(t.rotation.w + t.rotation.x + t.rotation.y + t.rotation.z))
      return {StatusCode::kInvalidArgument,
              "joint '" + names[i] + "' has a non-finite rest transform"};
  }
  return Status::Ok();
}

}  // namespace gait
