#include "gait/core/leg_map.h"

#include <string>

namespace gait {

Status LegMap::validate(const Skeleton& s) const {
  const int n = s.joint_count();
  auto in_range = [n](int j) { return j >= 0 && j < n; };
  if (!in_range(hips))
    return {StatusCode::kInvalidArgument, "leg map: hips joint is not set"};
  for (int side = 0; side < kSideCount; ++side) {
    const LegJoints& l = legs[side];
    const std::string who = side_name(static_cast<Side>(side));
    if (!in_range(l.upper) || !in_range(l.lower) || !in_range(l.foot))
      return {StatusCode::kInvalidArgument,
              "leg map: " + who + " upper leg, lower leg and foot must all be set"};
    if (l.toe != kNoJoint && !in_range(l.toe))
      return {StatusCode::kInvalidArgument, "leg map: " + who + " toe out of range"};
    if (!s.is_descendant(l.upper, hips))
      return {StatusCode::kInvalidArgument,
              "leg map: " + who + " upper leg '" + s.names[l.upper] +
                  "' is not below the hips '" + s.names[hips] + "'"};
    if (!s.is_descendant(l.lower, l.upper) || l.lower == l.upper)
      return {StatusCode::kInvalidArgument,
              "leg map: " + who + " lower leg '" + s.names[l.lower] +
                  "' is not a child of the upper leg '" + s.names[l.upper] + "'"};
    if (!s.is_descendant(l.foot, l.lower) || l.foot == l.lower)
      return {StatusCode::kInvalidArgument,
              "leg map: " + who + " foot '" + s.names[l.foot] +
                  "' is not a child of the lower leg '" + s.names[l.lower] + "'"};
    if (l.toe != kNoJoint && (!s.is_descendant(l.toe, l.foot) || l.toe == l.foot))
      return {StatusCode::kInvalidArgument,
              "leg map: " + who + " toe '" + s.names[l.toe] +
                  "' is not a child of the foot '" + s.names[l.foot] + "'"};
  }
  if (legs[0].upper == legs[1].upper)
    return {StatusCode::kInvalidArgument, "leg map: left and right legs are the same joints"};
  return Status::Ok();
}

}  // namespace gait
