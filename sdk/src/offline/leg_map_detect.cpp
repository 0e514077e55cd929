#include "gait/offline/leg_map_detect.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <sstream>
#include <vector>

namespace gait {
namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

// Drops a namespace such as "mixamorig:" and lower-cases.
std::string normalized(std::string_view name) {
  const size_t colon = name.rfind(':');
  if (colon != std::string_view::npos) name = name.substr(colon + 1);
  return lower(name);
}

// One naming scheme: candidate names per role, with {S} standing for the
// side token of that scheme.
struct Scheme {
  const char* name;
  std::array<const char*, 2> side;  // left, right tokens
  std::vector<const char*> upper, lower, foot, toe;
};

const std::vector<Scheme>& schemes() {
  static const std::vector<Scheme> kSchemes = {
      {"CMU/Mixamo", {"left", "right"},
       {"{S}upleg", "{S}thigh"}, {"{S}leg", "{S}shin", "{S}calf"},
       {"{S}foot"}, {"{S}toebase", "{S}toe"}},
      {"Daz", {"l", "r"}, {"{S}thigh"}, {"{S}shin"}, {"{S}foot"}, {"{S}toe"}},
      {"Blender/Rigify", {"l", "r"},
       {"def-thigh.{S}", "thigh.{S}", "upperleg.{S}", "upper_leg.{S}", "thigh_{S}"},
       {"def-shin.{S}", "shin.{S}", "lowerleg.{S}", "lower_leg.{S}", "shin_{S}"},
       {"def-foot.{S}", "foot.{S}", "foot_{S}"},
       {"def-toe.{S}", "toe.{S}", "toe_{S}", "toes.{S}"}},
      {"Unreal", {"l", "r"}, {"thigh_{S}"}, {"calf_{S}"}, {"foot_{S}"}, {"ball_{S}"}},
      {"CesiumMan", {"l", "r"}, {"leg_joint_{S}_1"}, {"leg_joint_{S}_2"},
       {"leg_joint_{S}_3"}, {"leg_joint_{S}_5", "leg_joint_{S}_4"}},
  };
  return kSchemes;
}

std::string fill(const char* pattern, const char* side) {
  std::string s(pattern);
  const size_t at = s.find("{S}");
  if (at != std::string::npos) s.replace(at, 3, side);
  return s;
}

int find_normalized(const Skeleton& s, const std::string& want) {
  for (int i = 0; i < s.joint_count(); ++i)
    if (normalized(s.names[i]) == want) return i;
  return kNoJoint;
}

int find_any(const Skeleton& s, const std::vector<const char*>& patterns,
             const char* side) {
  for (const char* p : patterns) {
    const int j = find_normalized(s, fill(p, side));
    if (j != kNoJoint) return j;
  }
  return kNoJoint;
}

int common_ancestor(const Skeleton& s, int a, int b) {
  for (int x = s.parents[a]; x != kNoJoint; x = s.parents[x])
    if (s.is_descendant(b, x)) return x;
  return kNoJoint;
}

// The joint names for an error message: the first 40 (each cut at 60
// characters), then how many more, so a skeleton of thousands of joints
// still gives one short line.
std::string joint_list(const Skeleton& s) {
  constexpr int kShown = 40;
  constexpr size_t kNameChars = 60;
  std::ostringstream out;
  for (int i = 0; i < s.joint_count() && i < kShown; ++i) {
    if (i) out << ", ";
    const std::string& n = s.names[i];
    out << (n.size() > kNameChars ? n.substr(0, kNameChars) + "..." : n);
  }
  if (s.joint_count() > kShown)
    out << " and " << s.joint_count() - kShown << " more (" << s.joint_count() << " joints)";
  return out.str();
}

Status resolve(const Skeleton& s, const std::string& name, const char* role,
               int* joint) {
  if (name.empty()) return Status::Ok();
  *joint = s.find(name);
  if (*joint == kNoJoint) *joint = find_normalized(s, normalized(name));
  if (*joint == kNoJoint)
    return {StatusCode::kNotFound, std::string("leg map: ") + role + " joint '" +
                                       name + "' is not in the skeleton; joints: " +
                                       joint_list(s)};
  return Status::Ok();
}

}  // namespace

Result<LegMapNames> parse_leg_map_names(const std::string& spec) {
  LegMapNames names;
  std::stringstream in(spec);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos)
      return Status{StatusCode::kParseError,
                    "--legs: expected key=value, got '" + item + "'"};
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "hips") {
      names.hips = value;
      continue;
    }
    int side = key == "left" ? 0 : key == "right" ? 1 : -1;
    if (side < 0)
      return Status{StatusCode::kParseError,
                    "--legs: unknown key '" + key + "' (want hips, left, right)"};
    std::vector<std::string> parts;
    std::stringstream chain(value);
    std::string part;
    while (std::getline(chain, part, ':')) parts.push_back(part);
    if (parts.size() < 3 || parts.size() > 4)
      return Status{StatusCode::kParseError,
                    "--legs: " + key + " needs upper:lower:foot[:toe], got '" + value + "'"};
    names.upper[side] = parts[0];
    names.lower[side] = parts[1];
    names.foot[side] = parts[2];
    if (parts.size() == 4) names.toe[side] = parts[3];
  }
  return names;
}

Result<LegMap> detect_leg_map(const Skeleton& s, const LegMapNames& overrides) {
  GAIT_RETURN_IF_ERROR(s.validate());
  LegMap best;
  const char* scheme_name = nullptr;
  for (const Scheme& scheme : schemes()) {
    LegMap m;
    bool complete = true;
    for (int side = 0; side < kSideCount; ++side) {
      const char* tok = scheme.side[side];
      LegJoints& l = m.legs[side];
      l.upper = find_any(s, scheme.upper, tok);
      l.lower = find_any(s, scheme.lower, tok);
      l.foot = find_any(s, scheme.foot, tok);
      l.toe = find_any(s, scheme.toe, tok);
      if (l.upper == kNoJoint || l.lower == kNoJoint || l.foot == kNoJoint)
        complete = false;
    }
    if (complete) {
      best = m;
      scheme_name = scheme.name;
      break;
    }
  }
  // Apply overrides on top of whatever was detected.
  GAIT_RETURN_IF_ERROR(resolve(s, overrides.hips, "hips", &best.hips));
  for (int side = 0; side < kSideCount; ++side) {
    LegJoints& l = best.legs[side];
    GAIT_RETURN_IF_ERROR(resolve(s, overrides.upper[side], "upper leg", &l.upper));
    GAIT_RETURN_IF_ERROR(resolve(s, overrides.lower[side], "lower leg", &l.lower));
    GAIT_RETURN_IF_ERROR(resolve(s, overrides.foot[side], "foot", &l.foot));
    GAIT_RETURN_IF_ERROR(resolve(s, overrides.toe[side], "toe", &l.toe));
  }
  for (const LegJoints& l : best.legs) {
    if (l.upper == kNoJoint || l.lower == kNoJoint || l.foot == kNoJoint)
      return Status{StatusCode::kNotFound,
                    "leg map: could not find hips, upper leg, lower leg and foot "
                    "for both sides (naming schemes tried: CMU/Mixamo, Daz, "
                    "Blender/Rigify, Unreal, CesiumMan; give them with --legs "
                    "hips=H,left=UPPER:LOWER:FOOT[:TOE],right=...). Joints found: " +
                        joint_list(s)};
  }
  if (best.hips == kNoJoint)
    best.hips = common_ancestor(s, best.legs[0].upper, best.legs[1].upper);
  if (best.hips == kNoJoint)
    return Status{StatusCode::kNotFound,
                  "leg map: the two upper legs '" + s.names[best.legs[0].upper] +
                      "' and '" + s.names[best.legs[1].upper] +
                      "' share no ancestor to serve as the hips"};
  // A foot that is not below its lower leg is an IK-style rig (e.g.
  // RobotExpressive): say so plainly instead of the generic message.
  for (int side = 0; side < kSideCount; ++side) {
    const LegJoints& l = best.legs[side];
    if (!s.is_descendant(l.foot, l.lower)) {
      return Status{StatusCode::kUnsupported,
                    std::string("leg map: the ") + side_name(static_cast<Side>(side)) +
                        " foot '" + s.names[l.foot] + "' is not a child of the lower leg '" +
                        s.names[l.lower] +
                        "': this looks like an IK rig whose feet are driven by "
                        "targets, not by the leg chain. Gait needs a "
                        "forward-kinematic leg (upper leg -> lower leg -> foot); "
                        "bake the IK to FK in your DCC tool first"};
    }
  }
  if (Status st = best.validate(s); !st.ok())
    return Status{st.code(), st.message() + (scheme_name ? std::string(" (scheme ") +
                                                              scheme_name + ")"
                                                        : std::string())};
  return best;
}

}  // namespace gait
