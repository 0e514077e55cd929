#include "gait/offline/leg_map_detect.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <sstream>
#include <vector>

#include "gait/core/fk.h"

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
  const char* example;
};

const std::vector<Scheme>& schemes() {
  static const std::vector<Scheme> kSchemes = {
      {"CMU/Mixamo", {"left", "right"},
       {"{S}upleg", "{S}thigh"}, {"{S}leg", "{S}shin", "{S}calf"},
       {"{S}foot"}, {"{S}toebase", "{S}toe"},
       "LeftUpLeg > LeftLeg > LeftFoot > LeftToeBase (also mixamorig:LeftUpLeg ...)"},
      {"3ds Max / cgspeed", {"left", "right"}, {"{S}hip"}, {"{S}knee"}, {"{S}ankle"},
       {"{S}toe"}, "LeftHip > LeftKnee > LeftAnkle > LeftToe"},
      {"Daz", {"l", "r"}, {"{S}thigh"}, {"{S}shin"}, {"{S}foot"}, {"{S}toe"},
       "lThigh > lShin > lFoot"},
      {"ASF/AMC", {"l", "r"}, {"{S}femur"}, {"{S}tibia"}, {"{S}foot"}, {"{S}toes"},
       "lfemur > ltibia > lfoot > ltoes"},
      {"VRM", {"l", "r"}, {"j_bip_{S}_upperleg"}, {"j_bip_{S}_lowerleg"},
       {"j_bip_{S}_foot"}, {"j_bip_{S}_toebase"},
       "J_Bip_L_UpperLeg > J_Bip_L_LowerLeg > J_Bip_L_Foot > J_Bip_L_ToeBase"},
      {"Blender/Rigify", {"l", "r"},
       {"def-thigh.{S}", "thigh.{S}", "upperleg.{S}", "upper_leg.{S}", "thigh_{S}"},
       {"def-shin.{S}", "shin.{S}", "lowerleg.{S}", "lower_leg.{S}", "shin_{S}"},
       {"def-foot.{S}", "foot.{S}", "foot_{S}"},
       {"def-toe.{S}", "toe.{S}", "toe_{S}", "toes.{S}"},
       "thigh.L > shin.L > foot.L > toe.L (also DEF-thigh.L, UpperLeg.L > LowerLeg.L > Foot.L)"},
      {"Unreal", {"l", "r"}, {"thigh_{S}"}, {"calf_{S}"}, {"foot_{S}"}, {"ball_{S}"},
       "thigh_l > calf_l > foot_l > ball_l"},
      {"CesiumMan", {"l", "r"}, {"leg_joint_{S}_1"}, {"leg_joint_{S}_2"},
       {"leg_joint_{S}_3"}, {"leg_joint_{S}_5", "leg_joint_{S}_4"},
       "leg_joint_L_1 > leg_joint_L_2 > leg_joint_L_3 > leg_joint_L_5"},
  };
  return kSchemes;
}

std::string scheme_names() {
  std::string out;
  for (const Scheme& s : schemes()) {
    if (!out.empty()) out += ", ";
    out += s.name;
  }
  return out;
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

// The first naming scheme that names upper, lower and foot on both sides.
struct NamedLegs {
  LegMap map;
  const char* scheme = nullptr;  // nullptr: no scheme matched
};

NamedLegs named_legs(const Skeleton& s) {
  NamedLegs out;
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
      if (l.upper == kNoJoint || l.lower == kNoJoint || l.foot == kNoJoint) complete = false;
    }
    if (complete) {
      m.hips = common_ancestor(s, m.legs[0].upper, m.legs[1].upper);
      out.map = m;
      out.scheme = scheme.name;
      return out;
    }
  }
  return out;
}

// Which side a joint's name says, from the side tokens of the schemes:
// -1 none, 0 left, 1 right.
int side_from_name(const std::string& name) {
  const std::string n = normalized(name);
  auto has_word = [&](const std::string& w) { return n.find(w) != std::string::npos; };
  const bool l = has_word("left") || n.rfind("l", 0) == 0 || has_word("_l") ||
                 has_word(".l") || has_word("_l_");
  const bool r = has_word("right") || n.rfind("r", 0) == 0 || has_word("_r") ||
                 has_word(".r") || has_word("_r_");
  if (has_word("left") && !has_word("right")) return 0;
  if (has_word("right") && !has_word("left")) return 1;
  if (l && !r) return 0;
  if (r && !l) return 1;
  return -1;
}

// One candidate leg: the chain from the pelvis' child to the lowest joint
// below it, and the roles read from it.
struct Chain {
  std::vector<int> joints;  // from the pelvis' child down to the lowest joint
  LegJoints leg;
  bool shaped = false;      // upper, lower and foot were found
  std::string why_not;      // when !shaped
};

struct Body {
  const Skeleton& s;
  std::vector<Vec3> p;  // model-space positions
  Vec3 up;
  std::vector<float> h;  // height along up
  std::vector<std::vector<int>> children;
  const Clip* clip;

  float height(int j) const { return h[j]; }
  Vec3 flat(const Vec3& v) const { return v - up * glm::dot(v, up); }
};

// A joint that only marks where a bone ends: a leaf with no rotation of its
// own (BVH End Sites, kept as "<parent>_End" joints, and exporters' "_end"
// bones), or one that never rotates in the clip.
bool is_end_marker(const Body& b, int j) {
  if (!b.children[j].empty()) return false;
  const Quat& q = b.s.rest[j].rotation;
  const bool identity = std::abs(std::abs(q.w) - 1.0f) < 1e-6f;
  if (!identity) return false;
  const std::string n = lower(b.s.names[j]);
  if (n.size() >= 3 && n.compare(n.size() - 3, 3, "end") == 0) return true;
  if (!b.clip || b.clip->joint_count != b.s.joint_count() || b.clip->frame_count == 0)
    return false;
  for (int f = 0; f < b.clip->frame_count; ++f)
    if (std::abs(std::abs(b.clip->frame(f)[j].rotation.w) - 1.0f) > 1e-6f) return false;
  return true;
}

// The farthest horizontal reach from `from` of any joint in j's subtree.
float horizontal_reach(const Body& b, int j, const Vec3& from, int* farthest) {
  float best = glm::length(b.flat(b.p[j] - from));
  *farthest = j;
  for (int c : b.children[j]) {
    int f = kNoJoint;
    const float r = horizontal_reach(b, c, from, &f);
    if (r > best) best = r, *farthest = f;
  }
  return best;
}

// Reads upper leg, knee, foot and toe from a chain below `pelvis`.
void shape_chain(const Body& b, int pelvis, float ground, Chain* c) {
  const std::vector<int>& j = c->joints;
  const int n = static_cast<int>(j.size());
  const float hp = b.height(pelvis) - ground;
  int foot = -1;
  for (int i = 0; i < n; ++i)
    if (b.height(j[i]) - ground <= 0.25f * hp) {
      foot = i;
      break;
    }
  if (foot < 2) {
    c->why_not = foot < 0 ? "no joint near the ground"
                          : "fewer than two joints above its foot '" + b.s.names[j[foot]] + "'";
    return;
  }
  const float mid = 0.5f * (hp + b.height(j[foot]) - ground);
  int knee = 1;
  for (int i = 2; i < foot; ++i)
    if (std::abs(b.height(j[i]) - ground - mid) < std::abs(b.height(j[knee]) - ground - mid))
      knee = i;
  int upper = knee - 1;
  // A thigh split into collinear pieces (a twist bone in the chain) starts
  // at its first piece.
  const Vec3 thigh = b.p[j[knee]] - b.p[j[upper]];
  while (upper > 0) {
    const Vec3 piece = b.p[j[upper]] - b.p[j[upper - 1]];
    const float len = glm::length(piece), tl = glm::length(thigh);
    if (len < 0.02f * hp || tl <= 0.0f) break;
    if (glm::dot(piece, thigh) / (len * tl) < std::cos(10.0f * kPi / 180.0f)) break;
    --upper;
  }
  const float thigh_len = glm::length(b.p[j[knee]] - b.p[j[upper]]);
  const float shin_len = glm::length(b.p[j[foot]] - b.p[j[knee]]);
  if (thigh_len < 0.15f * hp || shin_len < 0.15f * hp) {
    c->why_not = "its thigh or shin is shorter than 15 % of the pelvis height";
    return;
  }
  c->leg.upper = j[upper];
  c->leg.lower = j[knee];
  c->leg.foot = j[foot];
  // The toe: the foot's child reaching farthest forward or back (toes reach
  // farther than heels), unless it only marks the tip.
  float best = -1.0f;
  int toe = kNoJoint;
  for (int child : b.children[j[foot]]) {
    int far = kNoJoint;
    const float r = horizontal_reach(b, child, b.p[j[foot]], &far);
    if (r > best) best = r, toe = child;
  }
  if (toe != kNoJoint && is_end_marker(b, toe)) toe = kNoJoint;
  c->leg.toe = toe;
  c->shaped = true;
}

std::string chain_text(const Skeleton& s, int pelvis, const std::vector<int>& joints) {
  std::string t = s.names[pelvis];
  for (int j : joints) t += " > " + s.names[j];
  return t;
}

// The body's forward direction from where the feet point (foot -> farthest
// point of its subtree, on the ground plane); zero when they do not tell.
Vec3 forward_from_feet(const Body& b, const LegJoints legs[2], float hp) {
  Vec3 sum(0.0f);
  for (int k = 0; k < 2; ++k) {
    int tip = kNoJoint;
    float best = -1.0f;
    for (int child : b.children[legs[k].foot]) {
      int far = kNoJoint;
      const float r = horizontal_reach(b, child, b.p[legs[k].foot], &far);
      if (r > best) best = r, tip = far;
    }
    if (tip != kNoJoint) sum += b.flat(b.p[tip] - b.p[legs[k].foot]);
  }
  if (glm::length(sum) < 0.05f * hp) return Vec3(0.0f);
  return glm::normalize(sum);
}

// The pelvis' travel over the clip, on the ground plane; zero without one.
Vec3 forward_from_travel(const Body& b, int pelvis, float hp) {
  const Clip* clip = b.clip;
  if (!clip || clip->frame_count < 2 || clip->joint_count != b.s.joint_count()) return Vec3(0.0f);
  std::vector<Transform> m0(b.s.joint_count()), m1(b.s.joint_count());
  local_to_model_unchecked(b.s.parents, clip->frame(0), m0);
  local_to_model_unchecked(b.s.parents, clip->frame(clip->frame_count - 1), m1);
  const Vec3 d = b.flat(m1[pelvis].translation - m0[pelvis].translation);
  if (!(glm::length(d) > 0.2f * hp)) return Vec3(0.0f);
  return glm::normalize(d);
}

struct StructureResult {
  LegMap map;
  bool found = false;
  std::string found_text;  // what was found, for the error message
};

StructureResult legs_by_structure(const Body& b, const NamedLegs& named) {
  StructureResult out;
  const Skeleton& s = b.s;
  const int n = s.joint_count();
  float ground = b.h[0];
  for (int j = 0; j < n; ++j) ground = std::min(ground, b.h[j]);
  // Lowest joint of each subtree (parents precede children).
  std::vector<int> lowest(n);
  for (int j = 0; j < n; ++j) lowest[j] = j;
  for (int j = n - 1; j >= 0; --j) {
    const int p = s.parents[j];
    if (p != kNoJoint && b.h[lowest[j]] < b.h[lowest[p]]) lowest[p] = lowest[j];
  }
  std::vector<int> depth(n, 0);
  for (int j = 0; j < n; ++j) depth[j] = s.parents[j] == kNoJoint ? 0 : depth[s.parents[j]] + 1;

  int best_pelvis = kNoJoint;
  std::vector<Chain> best_chains;
  std::string near_misses;
  for (int pelvis = 0; pelvis < n; ++pelvis) {
    if (b.children[pelvis].size() < 2) continue;
    const float hp = b.h[pelvis] - ground;
    if (!(hp > 0.0f)) continue;
    std::vector<Chain> legs;
    std::vector<Chain> rejected;
    for (int child : b.children[pelvis]) {
      if (b.h[lowest[child]] - ground > 0.15f * hp) continue;  // does not reach the ground
      Chain c;
      for (int j = lowest[child]; j != pelvis; j = s.parents[j]) c.joints.push_back(j);
      std::reverse(c.joints.begin(), c.joints.end());
      if (c.joints.size() < 3) {
        c.why_not = "fewer than 3 joints";
      } else {
        shape_chain(b, pelvis, ground, &c);
      }
      (c.shaped ? legs : rejected).push_back(std::move(c));
    }
    if (legs.size() + rejected.size() >= 2 && legs.size() < 2) {
      for (const Chain& c : rejected)
        near_misses += "; '" + chain_text(s, pelvis, c.joints) + "' (" + c.why_not + ")";
      for (const Chain& c : legs)
        near_misses += "; '" + chain_text(s, pelvis, c.joints) + "' (a leg)";
    }
    if (legs.size() < 2) continue;
    if (best_pelvis == kNoJoint || depth[pelvis] > depth[best_pelvis]) {
      best_pelvis = pelvis;
      best_chains = std::move(legs);
    }
  }
  if (best_pelvis == kNoJoint) {
    std::vector<int> order(n);
    for (int j = 0; j < n; ++j) order[j] = j;
    std::stable_sort(order.begin(), order.end(), [&](int a, int c) { return b.h[a] < b.h[c]; });
    std::string low;
    for (int k = 0; k < std::min(n, 4); ++k) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " (%.3g up)", b.h[order[k]] - ground);
      low += (k ? ", '" : "'") + s.names[order[k]] + "'" + buf;
    }
    out.found_text = "lowest joints: " + low +
                     (near_misses.empty() ? "; no joint has two chains reaching them"
                                          : near_misses);
    return out;
  }
  // More than two chains reach the ground (a tail, a skirt, more legs):
  // the named legs first, then the lowest-reaching.
  auto named_rank = [&](const Chain& c) {
    if (!named.scheme) return 1;
    for (const LegJoints& l : named.map.legs)
      if (std::find(c.joints.begin(), c.joints.end(), l.upper) != c.joints.end()) return 0;
    return 1;
  };
  std::stable_sort(best_chains.begin(), best_chains.end(), [&](const Chain& a, const Chain& c) {
    const int ra = named_rank(a), rc = named_rank(c);
    if (ra != rc) return ra < rc;
    return b.h[a.joints.back()] < b.h[c.joints.back()];
  });
  LegJoints pair[2] = {best_chains[0].leg, best_chains[1].leg};
  const float hp = b.h[best_pelvis] - ground;
  // Left is up x forward.
  Vec3 forward = forward_from_feet(b, pair, hp);
  if (glm::length(forward) == 0.0f) forward = forward_from_travel(b, best_pelvis, hp);
  int first_is_left = -1;
  if (glm::length(forward) > 0.0f) {
    const Vec3 left = glm::cross(b.up, forward);
    const float d = glm::dot(b.p[pair[0].upper] - b.p[pair[1].upper], left);
    if (std::abs(d) > 0.01f * hp) first_is_left = d > 0.0f ? 1 : 0;
  }
  if (first_is_left < 0) {
    const int s0 = side_from_name(s.names[pair[0].upper]);
    const int s1 = side_from_name(s.names[pair[1].upper]);
    if (s0 >= 0 && s1 >= 0 && s0 != s1) first_is_left = s0 == 0 ? 1 : 0;
  }
  if (first_is_left < 0) {
    out.found_text = "two legs below '" + s.names[best_pelvis] + "' ('" +
                     s.names[pair[0].upper] + "' and '" + s.names[pair[1].upper] +
                     "'), but neither the feet, the travel nor the names tell left from right";
    return out;
  }
  out.map.hips = best_pelvis;
  out.map.legs[static_cast<int>(Side::kLeft)] = first_is_left ? pair[0] : pair[1];
  out.map.legs[static_cast<int>(Side::kRight)] = first_is_left ? pair[1] : pair[0];
  out.found = true;
  return out;
}

Body make_body(const Skeleton& s, const LegDetectOptions& o) {
  Body b{s, {}, glm::normalize(o.up), {}, {}, o.clip};
  const int n = s.joint_count();
  std::vector<Transform> model(n);
  const bool pose = o.pose.size() == static_cast<size_t>(n);
  local_to_model_unchecked(s.parents, pose ? o.pose : std::span<const Transform>(s.rest), model);
  b.p.resize(n);
  b.h.resize(n);
  b.children.resize(n);
  for (int j = 0; j < n; ++j) {
    b.p[j] = model[j].translation;
    b.h[j] = glm::dot(b.p[j], b.up);
    if (s.parents[j] != kNoJoint) b.children[s.parents[j]].push_back(j);
  }
  return b;
}

std::string how_to_give() {
  return "give them with --legs hips=H,left=UPPER:LOWER:FOOT[:TOE],right=... "
         "(naming schemes recognized: " + scheme_names() + ")";
}

}  // namespace

std::vector<LegNamingScheme> leg_naming_schemes() {
  std::vector<LegNamingScheme> out;
  for (const Scheme& s : schemes()) out.push_back({s.name, s.example});
  return out;
}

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

Result<LegMap> detect_leg_map(const Skeleton& s, const LegMapNames& overrides,
                              const LegDetectOptions& options) {
  GAIT_RETURN_IF_ERROR(s.validate());
  if (!options.pose.empty() && options.pose.size() != static_cast<size_t>(s.joint_count()))
    return Status{StatusCode::kInvalidArgument,
                  "leg map: the pose has " + std::to_string(options.pose.size()) +
                      " transforms for " + std::to_string(s.joint_count()) + " joints"};
  if (!(glm::length(options.up) > 0.0f) || !is_finite(options.up))
    return Status{StatusCode::kInvalidArgument, "leg map: the up axis must be a finite non-zero vector"};
  const NamedLegs named = named_legs(s);
  // A named foot that is not below its lower leg is an IK-style rig (e.g.
  // RobotExpressive): say so plainly instead of the generic message.
  if (named.scheme) {
    for (int side = 0; side < kSideCount; ++side) {
      const LegJoints& l = named.map.legs[side];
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
  }
  LegMap best;
  const Body body = make_body(s, options);
  const StructureResult structure = legs_by_structure(body, named);
  const char* how = nullptr;
  if (structure.found) {
    best = structure.map;
    how = "structure";
  } else if (named.scheme && named.map.hips != kNoJoint && named.map.validate(s).ok()) {
    best = named.map;
    how = named.scheme;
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
                    "leg map: found no two legs (a leg is a chain of at least 3 joints "
                    "that leaves the pelvis and reaches the lowest points of the pose); "
                    "found " + structure.found_text + ". " + how_to_give() +
                        ". Joints: " + joint_list(s)};
  }
  if (best.hips == kNoJoint)
    best.hips = common_ancestor(s, best.legs[0].upper, best.legs[1].upper);
  if (best.hips == kNoJoint)
    return Status{StatusCode::kNotFound,
                  "leg map: the two upper legs '" + s.names[best.legs[0].upper] +
                      "' and '" + s.names[best.legs[1].upper] +
                      "' share no ancestor to serve as the hips"};
  if (Status st = best.validate(s); !st.ok())
    return Status{st.code(), st.message() + (how ? std::string(" (legs found by ") + how + ")"
                                                 : std::string())};
  return best;
}

Result<LegMap> detect_leg_map(const Skeleton& s, const LegMapNames& overrides) {
  return detect_leg_map(s, overrides, LegDetectOptions{});
}

Result<LegMap> detect_leg_map(const Character& ch, const LegMapNames& overrides) {
  LegDetectOptions o;
  if (ch.clip.joint_count == ch.skeleton.joint_count() && ch.clip.frame_count > 0)
    o.clip = &ch.clip;
  Result<LegMap> rest = detect_leg_map(ch.skeleton, overrides, o);
  if (rest.ok() || rest.status().code() != StatusCode::kNotFound || !o.clip) return rest;
  // The rest pose may not stand (a bind pose lying down, a sitting pose):
  // the clip's first frame is a walk pose.
  o.pose = ch.clip.frame(0);
  Result<LegMap> first = detect_leg_map(ch.skeleton, overrides, o);
  if (first.ok()) return first;
  return rest;
}

}  // namespace gait
