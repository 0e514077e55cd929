// Finds the hips and leg chains of a skeleton from its structure, with joint
// names only as hints.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "gait/core/clip.h"
#include "gait/core/leg_map.h"
#include "gait/core/math.h"
#include "gait/core/skeleton.h"
#include "gait/core/status.h"
#include "gait/offline/character.h"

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

// The naming schemes detection takes as hints, in the order tried, with one
// example chain each (for messages and the docs).
struct LegNamingScheme {
  std::string name;
  std::string example;  // "LeftUpLeg > LeftLeg > LeftFoot > LeftToeBase"
};
std::vector<LegNamingScheme> leg_naming_schemes();

// Where detection reads the body from.
struct LegDetectOptions {
  // The skeleton's up axis (unit length). Gait's skeletons are +Y up; an
  // importer looking at a raw file may ask for +Z.
  Vec3 up{0.0f, 1.0f, 0.0f};
  // Local transforms of the pose to judge (one per joint); empty = the rest
  // pose (Skeleton::rest).
  std::span<const Transform> pose;
  // The clip, when there is one: a leaf joint that never rotates in it is an
  // end marker (not a toe), and the pelvis' travel tells forward when the
  // feet do not.
  const Clip* clip = nullptr;
};

// Detects the leg map from the skeleton's structure:
// - a leg is a chain of at least 3 joints (upper leg, lower leg, foot) that
//   leaves the pelvis and reaches the lowest points of the pose (within 15 %
//   of the pelvis' height above them). The pelvis is the deepest joint that
//   two such chains leave; it is the hips.
// - per chain: the foot is the first joint within 25 % of the pelvis' height
//   above the ground, the lower leg (knee) the joint above it closest to half
//   way between pelvis and foot, the upper leg the joint above the knee (a
//   thigh split into collinear pieces counts from its first piece). Thigh and
//   shin must each be at least 15 % of the pelvis' height.
// - the toe is the foot's child whose subtree reaches farthest horizontally,
//   unless that child is an end marker (a leaf with the identity rotation,
//   named "..._End" as BVH End Sites are, or that never rotates in the clip):
//   then the foot has only a tip.
// - left and right from the body's facing: the feet point forward (or, when
//   they do not tell, the pelvis travels forward over the clip); the left leg
//   is on the side of up x forward.
// Names are hints: they choose between more than two chains that reach the
// ground and between left and right when the body does not tell; when the
// structure finds no two legs, a complete naming scheme (see
// leg_naming_schemes()) is used. `overrides` replace any detected joint.
// Errors: kUnsupported for an IK-style rig (a named foot not below its lower
// leg); kNotFound when no two legs are found, naming what was found (the
// chains that reach the ground, the lowest joints) and how to give the legs.
Result<LegMap> detect_leg_map(const Skeleton& skeleton, const LegMapNames& overrides,
                              const LegDetectOptions& options);
// The rest pose, +Y up.
Result<LegMap> detect_leg_map(const Skeleton& skeleton, const LegMapNames& overrides = {});
// The rest pose, then (when that finds no two legs) the clip's first frame;
// the clip informs end markers and facing.
Result<LegMap> detect_leg_map(const Character& character, const LegMapNames& overrides = {});

}  // namespace gait
