#include "gait/offline/builtin_walker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gait/core/fk.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/runtime/motion_asset.h"
#include "gait/runtime/quality.h"

namespace gait {
namespace {

constexpr float kRadToDeg = 180.0f / kPi;
// A sole vertex this close to y = 0 (m) counts as touching the ground.
constexpr float kContactHeight = 0.005f;
// A part of the sole (heel, toes) this close to y = 0 (m) is on the ground:
// the vertices of a planted sole are at 0 to within 0.1 mm.
constexpr float kOnGround = 0.001f;

float deg(float rad) { return rad * kRadToDeg; }

// Sagittal joint angles (deg) read back from local rotations; the walker's
// rest rotations are the identity, so these are the joint angles.
float hip_flexion(const Quat& q) {  // thigh forward (+)
  const Vec3 d = q * Vec3(0, -1, 0);
  return deg(std::atan2(d.z, -d.y));
}
float knee_flexion(const Quat& q) {  // shank backward (+)
  const Vec3 d = q * Vec3(0, -1, 0);
  return deg(std::atan2(-d.z, -d.y));
}
float ankle_dorsiflexion(const Quat& q) {  // toes up (+)
  const Vec3 f = q * Vec3(0, 0, 1);
  return deg(std::atan2(f.y, f.z));
}

struct Side3 {
  int up, leg, foot, toe, arm;
};

// What the tests measure on a walker, frame by frame: world joint transforms
// (FK; the hips carry the world motion), the lowest sole vertex of each foot
// (skinned mesh vertices bound to foot and toe), whether the sole is flat, and
// the sagittal angles.
struct Measured {
  Character c;
  int n = 0;
  Side3 side[2];
  std::vector<std::vector<Transform>> world;
  std::vector<float> lowest[2];
  std::vector<bool> flat[2];
  // Lowest vertex of the heel (foot vertices behind the ankle) and of the
  // toes (vertices bound to the toe bone).
  std::vector<float> heel_low[2], toe_low[2];
  std::vector<float> hip[2], knee[2], ankle[2], shoulder[2];

  explicit Measured(const WalkerOptions& o = {}) : c(make_builtin_walker(o)) {
    const Skeleton& s = c.skeleton;
    n = c.clip.frame_count;
    const char* prefix[2] = {"Left", "Right"};
    for (int k = 0; k < 2; ++k) {
      const std::string p = prefix[k];
      side[k] = {s.find(p + "UpLeg"), s.find(p + "Leg"), s.find(p + "Foot"),
                 s.find(p + "ToeBase"), s.find(p + "Arm")};
    }
    const SkinnedMesh& m = *c.mesh;
    std::vector<Transform> rest_model(s.joint_count());
    local_to_model_unchecked(s.parents, s.rest, rest_model);
    for (int i = 0; i < n; ++i) {
      const auto local = c.clip.frame(i);
      std::vector<Transform> w(s.joint_count());
      local_to_model_unchecked(s.parents, local, w);
      for (int k = 0; k < 2; ++k) {
        float low = std::numeric_limits<float>::max();
        float heel = low, front = low, toes = low;
        for (size_t v = 0; v < m.positions.size(); ++v) {
          const int j = m.joints[v][0];
          if (j != side[k].foot && j != side[k].toe) continue;
          const Vec3 bone_local =
              Vec3(m.inverse_bind[j] * Vec4(m.positions[v], 1.0f));
          const float y = transform_point(w[j], bone_local).y;
          low = std::min(low, y);
          if (j == side[k].toe) toes = std::min(toes, y);
          // Behind or ahead of the ankle, in the rest pose.
          if (m.positions[v].z < rest_model[side[k].foot].translation.z)
            heel = std::min(heel, y);
          else
            front = std::min(front, y);
        }
        lowest[k].push_back(low);
        flat[k].push_back(heel < kContactHeight && front < kContactHeight);
        heel_low[k].push_back(heel);
        toe_low[k].push_back(toes);
        hip[k].push_back(hip_flexion(local[side[k].up].rotation));
        knee[k].push_back(knee_flexion(local[side[k].leg].rotation));
        ankle[k].push_back(ankle_dorsiflexion(local[side[k].foot].rotation));
        shoulder[k].push_back(hip_flexion(local[side[k].arm].rotation));
      }
      world.push_back(std::move(w));
    }
  }

  bool contact(int k, int i) const {
    return lowest[k][((i % n) + n) % n] < kContactHeight;
  }

  // First frame of contact of foot k (contact now, none the frame before).
  int strike(int k) const {
    for (int i = 0; i < n; ++i)
      if (contact(k, i) && !contact(k, i - 1)) return i;
    return -1;
  }

  // Fraction of the cycle foot k is in contact; the height is linear between
  // frames, so the threshold crossings are found between frames.
  double contact_fraction(int k) const {
    double in = 0.0;
    for (int i = 0; i < n; ++i) in += contact_part(k, i);
    return in / n;
  }
  double contact_part(int k, int i) const {
    const float a = lowest[k][i], b = lowest[k][(i + 1) % n];
    if (a < kContactHeight && b < kContactHeight) return 1.0;
    if (a >= kContactHeight && b >= kContactHeight) return 0.0;
    const double f = (kContactHeight - a) / (b - a);
    return a < kContactHeight ? f : 1.0 - f;
  }
  double double_support() const {
    double both = 0.0;
    const int sub = 200;
    for (int i = 0; i < n; ++i)
      for (int s = 0; s < sub; ++s) {
        const float f = (s + 0.5f) / sub;
        const float l =
            lowest[0][i] + (lowest[0][(i + 1) % n] - lowest[0][i]) * f;
        const float r =
            lowest[1][i] + (lowest[1][(i + 1) % n] - lowest[1][i]) * f;
        if (l < kContactHeight && r < kContactHeight) both += 1.0 / sub;
      }
    return both / n;
  }

  // Hips position of the would-be frame n, extrapolated quadratically from
  // the last three frames (exact for constant acceleration).
  Vec3 hips(int i) const { return c.clip.frame(i)[0].translation; }
  Vec3 hips_after_cycle() const {
    return 3.0f * hips(n - 1) - 3.0f * hips(n - 2) + hips(n - 3);
  }
  float stride() const { return hips_after_cycle().z - hips(0).z; }
  float cycle_seconds() const { return n / c.clip.fps; }

  // Frames of foot k in mid stance: single support on a flat sole.
  std::vector<int> mid_stance(int k) const {
    std::vector<int> out;
    for (int i = 0; i < n; ++i)
      if (flat[k][i] && lowest[1 - k][i] > 2.0f * kContactHeight)
        out.push_back(i);
    return out;
  }
};

const Measured& walker() {
  static const Measured m;
  return m;
}

float max_of(const std::vector<float>& v) {
  return *std::max_element(v.begin(), v.end());
}
float min_of(const std::vector<float>& v) {
  return *std::min_element(v.begin(), v.end());
}

// Values of v over [from, from + count) frames, wrapping around the cycle.
std::vector<float> window(const std::vector<float>& v, int from, int count) {
  std::vector<float> out;
  const int n = static_cast<int>(v.size());
  for (int i = 0; i < count; ++i) out.push_back(v[((from + i) % n + n) % n]);
  return out;
}

float correlation(const std::vector<float>& a, const std::vector<float>& b) {
  const size_t n = a.size();
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) ma += a[i], mb += b[i];
  ma /= n, mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return static_cast<float>(sab / std::sqrt(saa * sbb));
}

// One cycle's displacement of the body along the ground, measured on the
// same cycle sampled 10x denser (370 frames), where the quadratic
// extrapolation of the hips is exact to ~0.01 mm: a position in the next
// cycle is this much further on.
Vec3 cycle_shift(const WalkerOptions& options) {
  WalkerOptions o = options;
  o.frames = 370;
  o.fps = 300.0f;
  const Measured dense(o);
  Vec3 d = dense.hips_after_cycle() - dense.hips(0);
  d.y = 0.0f;
  return d;
}

// World position of `joint` at frame i of the endless walk (i may be past
// the cycle's frames: the next cycle, `shift` further on).
Vec3 joint_at(const Measured& w, int joint, int i, const Vec3& shift) {
  const int cycle = i >= 0 ? i / w.n : -((-i + w.n - 1) / w.n);
  return w.world[i - cycle * w.n][joint].translation +
         static_cast<float>(cycle) * shift;
}

float along_ground(const Vec3& d) { return glm::length(Vec2(d.x, d.z)); }

// Ground contact events of foot k, as frame numbers (the later ones may be
// past the cycle's frames): heel strike (the first frame with some of the
// sole on the ground), foot flat (heel and toes on the ground), heel-off
// (the last frame of foot flat) and toe-off (the last frame with the toes
// on the ground). -1 where not found.
struct Stance {
  int strike = -1, flat = -1, heel_off = -1, toe_off = -1;
};

Stance stance_of(const Measured& w, int k) {
  auto at = [&](const std::vector<float>& v, int i) {
    return v[((i % w.n) + w.n) % w.n];
  };
  auto heel = [&](int i) { return at(w.heel_low[k], i) < kOnGround; };
  auto toes = [&](int i) { return at(w.toe_low[k], i) < kOnGround; };
  Stance s;
  for (int i = 0; i < w.n && s.strike < 0; ++i)
    if ((heel(i) || toes(i)) && !heel(i - 1) && !toes(i - 1)) s.strike = i;
  if (s.strike < 0) return s;
  const int end = s.strike + w.n;
  int i = s.strike;
  while (i < end && !(heel(i) && toes(i))) ++i;
  if (i == end) return s;
  s.flat = i;
  while (i + 1 < end && heel(i + 1) && toes(i + 1)) ++i;
  s.heel_off = i;
  while (i + 1 < end && toes(i + 1)) ++i;
  s.toe_off = i;
  return s;
}

// The default walker and the same cycle sampled 10x denser (which also
// sees what happens between the default's frames), with their shifts.
struct Sampled {
  const char* name;
  const Measured* w;
  Vec3 shift;
};
const std::vector<Sampled>& default_and_dense() {
  static const Measured dense = [] {
    WalkerOptions o;
    o.frames = 370;
    o.fps = 300.0f;
    return Measured(o);
  }();
  static const std::vector<Sampled> all = {
      {"37 frames", &walker(), cycle_shift({})},
      {"370 frames", &dense, cycle_shift({})}};
  return all;
}

// Rotation vector of q (axis * angle, radians), shortest arc.
Vec3 log_map(Quat q) {
  if (q.w < 0) q = -q;
  const Vec3 v(q.x, q.y, q.z);
  const float s = glm::length(v);
  if (s < 1e-7f) return 2.0f * v;
  return v * (2.0f * std::atan2(s, q.w) / s);
}

TEST(BuiltinWalker, SkeletonValidatesAndLegMapIsDetected) {
  const Character& c = walker().c;
  ASSERT_TRUE(c.skeleton.validate().ok()) << c.skeleton.validate().to_string();
  EXPECT_GE(c.skeleton.joint_count(), 20);
  EXPECT_LE(c.skeleton.joint_count(), 24);
  const Result<LegMap> legs = detect_leg_map(c.skeleton);
  ASSERT_TRUE(legs.ok()) << legs.status().to_string();
  EXPECT_EQ(legs->hips, c.skeleton.find("Hips"));
  EXPECT_EQ(c.skeleton.parents[legs->hips], kNoJoint);
  EXPECT_EQ(legs->leg(Side::kLeft).upper, c.skeleton.find("LeftUpLeg"));
  EXPECT_EQ(legs->leg(Side::kLeft).toe, c.skeleton.find("LeftToeBase"));
  EXPECT_EQ(legs->leg(Side::kRight).foot, c.skeleton.find("RightFoot"));
  for (const char* name :
       {"Spine", "Spine1", "Neck", "Head", "LeftShoulder", "LeftArm",
        "LeftForeArm", "LeftHand", "RightShoulder", "RightArm", "RightForeArm",
        "RightHand"})
    EXPECT_NE(c.skeleton.find(name), kNoJoint) << name;
}

TEST(BuiltinWalker, RestPoseHasHumanProportionsFacingPlusZ) {
  const Skeleton& s = walker().c.skeleton;
  std::vector<Transform> m(s.joint_count());
  local_to_model_unchecked(s.parents, s.rest, m);
  auto at = [&](const char* name) { return m[s.find(name)].translation; };
  EXPECT_NEAR(glm::length(at("LeftUpLeg") - at("LeftLeg")), 0.45f, 0.02f);
  EXPECT_NEAR(glm::length(at("LeftLeg") - at("LeftFoot")), 0.43f, 0.02f);
  EXPECT_NEAR(at("LeftFoot").y, 0.08f, 0.01f);
  EXPECT_NEAR(at("LeftToeBase").z - at("LeftFoot").z, 0.14f, 0.01f);
  EXPECT_GT(at("LeftToeBase").z, at("LeftFoot").z);  // toes point along +Z
  EXPECT_GT(at("LeftUpLeg").x, 0.0f);                // the left leg is on +X
  EXPECT_LT(at("RightUpLeg").x, 0.0f);
  EXPECT_NEAR(at("LeftUpLeg").y, 0.96f, 0.03f);
  EXPECT_LT(at("LeftHand").y, at("LeftArm").y - 0.4f);  // arms hang down
  float top = 0.0f;
  for (const Vec3& p : walker().c.mesh->positions) top = std::max(top, p.y);
  EXPECT_NEAR(top, 1.75f, 0.03f);
}

TEST(BuiltinWalker, ClipIsOneCycleOf37FramesAt30Fps) {
  const Character& c = walker().c;
  EXPECT_EQ(c.name, "builtin_walker");
  EXPECT_EQ(c.source, "<builtin>");
  EXPECT_EQ(c.clip_name, "walk");
  ASSERT_TRUE(c.clip.validate().ok()) << c.clip.validate().to_string();
  EXPECT_EQ(c.clip.frame_count, 37);
  EXPECT_FLOAT_EQ(c.clip.fps, 30.0f);
  EXPECT_EQ(c.clip.joint_count, c.skeleton.joint_count());
  for (const Transform& t : c.clip.locals) {
    ASSERT_TRUE(is_finite(t.translation));
    ASSERT_NEAR(glm::length(Vec4(t.rotation.x, t.rotation.y, t.rotation.z,
                                 t.rotation.w)),
                1.0f, 1e-5f);
  }
  // No duplicated last frame: the last frame is not the first one again.
  const Measured& w = walker();
  EXPECT_GT(glm::length(w.hips(w.n - 1) - w.hips(0)), 1.0f);
}

TEST(BuiltinWalker, JointAnglesFollowClinicalGaitData) {
  const Measured& w = walker();
  const int n = w.n;
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k == 0 ? "left" : "right");
    const int hs = w.strike(k);
    ASSERT_GE(hs, 0);
    auto frames = [&](double fraction) {
      return static_cast<int>(std::lround(fraction * n));
    };
    // Hip: ~+30 flexion at heel strike, ~-10 extension late in stance.
    EXPECT_NEAR(w.hip[k][hs], 30.0f, 5.0f);
    EXPECT_GE(max_of(w.hip[k]), 25.0f);
    EXPECT_LE(max_of(w.hip[k]), 35.0f);
    const float hip_min =
        min_of(window(w.hip[k], hs + frames(0.3), frames(0.4)));
    EXPECT_NEAR(hip_min, -10.0f, 5.0f);
    EXPECT_NEAR(min_of(w.hip[k]), hip_min,
                1e-4f);  // the extension is in late stance
    // Knee: ~5 at heel strike, 15-20 in loading response, 0-5 in mid stance,
    // 60-65 peak in swing.
    EXPECT_NEAR(w.knee[k][hs], 5.0f, 5.0f);
    const float loading = max_of(window(w.knee[k], hs, frames(0.2)));
    EXPECT_GE(loading, 15.0f - 5.0f);
    EXPECT_LE(loading, 20.0f + 5.0f);
    const float mid = min_of(window(w.knee[k], hs + frames(0.2), frames(0.3)));
    EXPECT_GE(mid, 0.0f - 5.0f);
    EXPECT_LE(mid, 5.0f + 5.0f);
    EXPECT_GE(max_of(w.knee[k]), 60.0f - 5.0f);
    EXPECT_LE(max_of(w.knee[k]), 65.0f + 5.0f);
    // Ankle: ~0 at heel strike, 5-7 plantarflexion after it, ~+10
    // dorsiflexion late in stance, 15-20 plantarflexion at toe-off.
    EXPECT_NEAR(w.ankle[k][hs], 0.0f, 5.0f);
    const float after_strike = min_of(window(w.ankle[k], hs, frames(0.15)));
    EXPECT_GE(after_strike, -7.0f - 5.0f);
    EXPECT_LE(after_strike, -5.0f + 5.0f);
    const float late_stance =
        max_of(window(w.ankle[k], hs + frames(0.2), frames(0.35)));
    EXPECT_NEAR(late_stance, 10.0f, 5.0f);
    const float toe_off =
        min_of(window(w.ankle[k], hs + frames(0.5), frames(0.25)));
    EXPECT_GE(toe_off, -20.0f - 5.0f);
    EXPECT_LE(toe_off, -15.0f + 5.0f);
  }
}

TEST(BuiltinWalker, RightLegIsTheLeftHalfACycleLater) {
  const Measured& w = walker();
  // Heel strikes half a cycle apart (37 frames: 18 or 19).
  const int dl = (w.strike(1) - w.strike(0) + w.n) % w.n;
  EXPECT_GE(dl, w.n / 2 - 1);
  EXPECT_LE(dl, w.n / 2 + 1);
  // Same ranges on both sides.
  EXPECT_NEAR(max_of(w.knee[0]), max_of(w.knee[1]), 1.5f);
  EXPECT_NEAR(min_of(w.hip[0]), min_of(w.hip[1]), 1.5f);
}

TEST(BuiltinWalker, CycleLoopsSeamlessly) {
  // The would-be frame N (one cycle after frame 0) is extrapolated from the
  // end of the same cycle sampled 10x denser (370 frames at 300 fps), where a
  // quadratic extrapolation is accurate; it must match frame 0.
  WalkerOptions o;
  o.frames = 370;
  o.fps = 300.0f;
  const Measured dense(o);
  const Measured& w = walker();
  const Clip& clip = dense.c.clip;
  const int n = dense.n;
  for (int j = 0; j < clip.joint_count; ++j) {
    SCOPED_TRACE(dense.c.skeleton.names[j]);
    const Quat base = clip.frame(n - 1)[j].rotation;
    const Vec3 r2 = log_map(glm::inverse(base) * clip.frame(n - 2)[j].rotation);
    const Vec3 r3 = log_map(glm::inverse(base) * clip.frame(n - 3)[j].rotation);
    const Vec3 predicted = -3.0f * r2 + r3;  // rotation vector about frame n-1
    const Vec3 first =
        log_map(glm::inverse(base) * w.c.clip.frame(0)[j].rotation);
    EXPECT_LT(deg(glm::length(first - predicted)), 1.0f);
    // The dense clip samples the same cycle: every 10th frame is a frame of
    // the default clip.
    for (int i = 0; i < w.n; ++i) {
      const Quat a = clip.frame(10 * i)[j].rotation,
                 b = w.c.clip.frame(i)[j].rotation;
      ASSERT_LT(deg(glm::length(log_map(glm::inverse(a) * b))), 0.1f) << i;
    }
  }
  // Root: one stride along +Z per cycle, no lateral drift, same height.
  const Vec3 d = dense.hips_after_cycle() - dense.hips(0);
  EXPECT_GE(d.z, 1.2f);
  EXPECT_LE(d.z, 1.8f);
  EXPECT_LT(std::abs(d.x), 0.02f);
  EXPECT_LT(std::abs(d.y), 0.005f);
  EXPECT_NEAR(d.z, w.stride(), 0.01f);
  // No duplicated last frame: the hips' step across the seam of the default
  // clip is in line with the steps on either side of it.
  const float seam = w.hips(0).z + w.stride() - w.hips(w.n - 1).z;
  const float before = w.hips(w.n - 1).z - w.hips(w.n - 2).z;
  const float after = w.hips(1).z - w.hips(0).z;
  EXPECT_GT(seam, 0.7f * std::min(before, after));
  EXPECT_LT(seam, 1.3f * std::max(before, after));
}

TEST(BuiltinWalker, WalksAtAHumanSpeed) {
  const Measured& w = walker();
  const float speed = w.stride() / w.cycle_seconds();
  EXPECT_GE(speed, 1.0f);
  EXPECT_LE(speed, 1.5f);
  // Forward all the time.
  for (int i = 1; i < w.n; ++i) EXPECT_GT(w.hips(i).z, w.hips(i - 1).z) << i;
}

TEST(BuiltinWalker, StanceFootDoesNotSlideInMidStance) {
  const Measured& w = walker();
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k == 0 ? "left" : "right");
    const std::vector<int> frames = w.mid_stance(k);
    ASSERT_GE(frames.size(), 5u);  // ~0.13-0.33 of the cycle
    const Vec3 first = w.world[frames[0]][w.side[k].foot].translation;
    float drift = 0.0f;
    for (int i : frames) {
      EXPECT_LT(w.lowest[k][i], 0.002f) << i;  // it is the supporting foot
      const Vec3 p = w.world[i][w.side[k].foot].translation;
      drift = std::max(drift, glm::length(Vec2(p.x - first.x, p.z - first.z)));
    }
    EXPECT_LT(drift, 0.01f);
  }
}

// Gait's foot repair locks the ankle joint in world space in mid stance and,
// as the heel rises, pivots the foot about the locked toe joint. Real walking
// does the same (and so do the CMU clips): the heel strikes, the foot is flat
// by 8-12% of the cycle, the ankle stays put until heel-off, then the toes do
// until toe-off. The three tests below check that the walker does too.
TEST(BuiltinWalkerFeet, HeelStrikesFirstAndTheFootIsFlatSoonAfter) {
  for (const Sampled& sampled : default_and_dense()) {
    const Measured& w = *sampled.w;
    for (int k = 0; k < 2; ++k) {
      SCOPED_TRACE(std::string(sampled.name) + (k == 0 ? " left" : " right"));
      const Stance s = stance_of(w, k);
      ASSERT_GE(s.strike, 0);
      ASSERT_GT(s.flat, s.strike);
      // The heel touches first: only the heel is down at the strike.
      EXPECT_LT(w.heel_low[k][s.strike], kOnGround);
      EXPECT_GE(w.toe_low[k][s.strike], kOnGround);
      // Flat by 12% of the cycle.
      EXPECT_LE(s.flat - s.strike, std::lround(0.12 * w.n));
      // The foot rolls down on its heel: the ankle joint barely moves along
      // the ground meanwhile.
      const int ankle = w.side[k].foot;
      const Vec3 at_strike = joint_at(w, ankle, s.strike, sampled.shift);
      float moved = 0.0f;
      for (int i = s.strike; i <= s.flat; ++i)
        moved = std::max(
            moved,
            along_ground(joint_at(w, ankle, i, sampled.shift) - at_strike));
      EXPECT_LT(moved, 0.015f);
    }
  }
}

TEST(BuiltinWalkerFeet, AnkleJointStaysPutFromFootFlatToHeelOff) {
  for (const Sampled& sampled : default_and_dense()) {
    const Measured& w = *sampled.w;
    for (int k = 0; k < 2; ++k) {
      SCOPED_TRACE(std::string(sampled.name) + (k == 0 ? " left" : " right"));
      const Stance s = stance_of(w, k);
      ASSERT_GE(s.heel_off, 0);
      // The foot is flat through mid stance, to at least 25% of the cycle.
      EXPECT_GE(s.heel_off - s.strike, std::lround(0.25 * w.n));
      const int ankle = w.side[k].foot;
      const Vec3 at_flat = joint_at(w, ankle, s.flat, sampled.shift);
      float along = 0.0f, up = 0.0f;
      for (int i = s.flat; i <= s.heel_off; ++i) {
        const Vec3 d = joint_at(w, ankle, i, sampled.shift) - at_flat;
        along = std::max(along, along_ground(d));
        up = std::max(up, std::abs(d.y));
      }
      EXPECT_LT(along, 0.003f);
      EXPECT_LT(up, 0.003f);
    }
  }
}

TEST(BuiltinWalkerFeet, FootPivotsAboutTheToeJointFromHeelOffToToeOff) {
  for (const Sampled& sampled : default_and_dense()) {
    const Measured& w = *sampled.w;
    for (int k = 0; k < 2; ++k) {
      SCOPED_TRACE(std::string(sampled.name) + (k == 0 ? " left" : " right"));
      const Stance s = stance_of(w, k);
      ASSERT_GE(s.toe_off, 0);
      // Terminal stance and pre-swing: ~30% of the cycle; the toes leave
      // the ground ~60% of the cycle after the heel strike.
      EXPECT_GE(s.toe_off - s.heel_off, std::lround(0.2 * w.n));
      EXPECT_NEAR(static_cast<double>(s.toe_off - s.strike) / w.n, 0.6, 0.04);
      const int toe = w.side[k].toe;
      const Vec3 at_heel_off = joint_at(w, toe, s.heel_off, sampled.shift);
      float moved = 0.0f;
      for (int i = s.heel_off; i <= s.toe_off; ++i)
        moved = std::max(moved, glm::length(joint_at(w, toe, i, sampled.shift) -
                                            at_heel_off));
      EXPECT_LT(moved, 0.003f);
      // ...while the heel rises well off the ground.
      EXPECT_GT(w.heel_low[k][s.toe_off % w.n], 0.05f);
    }
  }
}

TEST(BuiltinWalkerFeet, PlantsHoldForOtherStridesAndHeights) {
  WalkerOptions shorter, longer, small;
  shorter.stride_scale = 0.8f;
  longer.stride_scale = 1.2f;
  small.height = 1.5f;
  for (const WalkerOptions& o : {shorter, longer, small}) {
    SCOPED_TRACE("stride_scale " + std::to_string(o.stride_scale) + " height " +
                 std::to_string(o.height));
    const Measured w(o);
    const Vec3 shift = cycle_shift(o);
    for (int k = 0; k < 2; ++k) {
      SCOPED_TRACE(k == 0 ? "left" : "right");
      const Stance s = stance_of(w, k);
      ASSERT_GE(s.toe_off, 0);
      const Vec3 ankle0 = joint_at(w, w.side[k].foot, s.flat, shift);
      for (int i = s.flat; i <= s.heel_off; ++i)
        EXPECT_LT(glm::length(joint_at(w, w.side[k].foot, i, shift) - ankle0),
                  0.003f)
            << i;
      const Vec3 toe0 = joint_at(w, w.side[k].toe, s.heel_off, shift);
      for (int i = s.heel_off; i <= s.toe_off; ++i)
        EXPECT_LT(glm::length(joint_at(w, w.side[k].toe, i, shift) - toe0),
                  0.003f)
            << i;
    }
  }
}

TEST(BuiltinWalker, FeetStayOnOrAboveTheGround) {
  const Measured& w = walker();
  for (int i = 0; i < w.n; ++i) {
    EXPECT_GE(w.lowest[0][i], -0.002f) << i;
    EXPECT_GE(w.lowest[1][i], -0.002f) << i;
    // Some foot carries the body in every frame.
    EXPECT_LT(std::min(w.lowest[0][i], w.lowest[1][i]), 0.002f) << i;
  }
}

TEST(BuiltinWalker, StanceAndDoubleSupportFractionsAreHuman) {
  const Measured& w = walker();
  const double left = w.contact_fraction(0), right = w.contact_fraction(1);
  const double both = w.double_support();
  EXPECT_GE(left, 0.58);
  EXPECT_LE(left, 0.65);
  EXPECT_GE(right, 0.58);
  EXPECT_LE(right, 0.65);
  EXPECT_GE(both, 0.18);
  EXPECT_LE(both, 0.26);
  // Double support is the overlap: stance L + stance R - 1.
  EXPECT_NEAR(both, left + right - 1.0, 0.01);
}

TEST(BuiltinWalker, SwingFootClearsTheGround) {
  const Measured& w = walker();
  for (int k = 0; k < 2; ++k) {
    // Frames of single support of the other foot, away from this foot's own
    // contact: the foot is in the air.
    float clearance = std::numeric_limits<float>::max();
    for (int i = 0; i < w.n; ++i) {
      bool near_contact = false;
      for (int d = -3; d <= 3; ++d)
        near_contact = near_contact || w.contact(k, i + d);
      if (!near_contact) clearance = std::min(clearance, w.lowest[k][i]);
    }
    EXPECT_GT(clearance, 0.01f) << (k == 0 ? "left" : "right");
  }
}

TEST(BuiltinWalker, PelvisMovesLikeAHumans) {
  const Measured& w = walker();
  std::vector<float> y, yaw, obliquity;
  for (int i = 0; i < w.n; ++i) {
    const Quat q = w.c.clip.frame(i)[0].rotation;
    y.push_back(w.hips(i).y);
    yaw.push_back(deg(yaw_of(q)));
    obliquity.push_back(
        deg(std::asin((q * Vec3(1, 0, 0)).y)));  // +: left side up
  }
  const float travel = max_of(y) - min_of(y);
  EXPECT_GE(travel, 0.03f);
  EXPECT_LE(travel, 0.06f);
  EXPECT_NEAR(max_of(yaw), 4.0f, 1.0f);
  EXPECT_NEAR(min_of(yaw), -4.0f, 1.0f);
  EXPECT_NEAR(max_of(obliquity), 5.0f, 1.0f);
  EXPECT_NEAR(min_of(obliquity), -5.0f, 1.0f);
  // The side of the swinging leg drops: left up while the left foot is down
  // alone.
  const std::vector<int> left_mid = w.mid_stance(0);
  ASSERT_FALSE(left_mid.empty());
  EXPECT_GT(obliquity[left_mid[0]], 0.0f);
  // The thorax counter-rotates against the pelvis.
  const int spine1 = w.c.skeleton.find("Spine1");
  std::vector<float> thorax;
  for (int i = 0; i < w.n; ++i)
    thorax.push_back(deg(yaw_of(w.world[i][spine1].rotation)));
  EXPECT_LT(correlation(yaw, thorax), -0.9f);
}

TEST(BuiltinWalker, ArmsSwingOppositeToTheLegs) {
  const Measured& w = walker();
  EXPECT_GT(correlation(w.shoulder[0], w.hip[1]), 0.7f);
  EXPECT_LT(correlation(w.shoulder[0], w.hip[0]), -0.7f);
  EXPECT_GT(correlation(w.shoulder[1], w.hip[0]), 0.7f);
  // When the right leg is furthest forward, so is the left hand.
  const int right_forward = static_cast<int>(
      std::max_element(w.hip[1].begin(), w.hip[1].end()) - w.hip[1].begin());
  const Skeleton& s = w.c.skeleton;
  const auto& frame = w.world[right_forward];
  EXPECT_GT(frame[s.find("LeftHand")].translation.z,
            frame[s.find("RightHand")].translation.z + 0.1f);
}

TEST(BuiltinWalker, MeshIsSkinnable) {
  const Character& c = walker().c;
  ASSERT_TRUE(c.mesh.has_value());
  const SkinnedMesh& m = *c.mesh;
  const size_t nv = m.positions.size();
  ASSERT_GT(nv, 0u);
  EXPECT_EQ(m.normals.size(), nv);
  EXPECT_EQ(m.joints.size(), nv);
  EXPECT_EQ(m.weights.size(), nv);
  ASSERT_EQ(m.inverse_bind.size(),
            static_cast<size_t>(c.skeleton.joint_count()));
  ASSERT_EQ(m.indices.size() % 3, 0u);
  EXPECT_GT(m.indices.size() / 3, 1000u);
  EXPECT_LT(m.indices.size() / 3, 20000u);
  for (uint32_t i : m.indices) ASSERT_LT(i, nv);
  EXPECT_FLOAT_EQ(m.base_color.r, m.base_color.g);
  EXPECT_FLOAT_EQ(m.base_color.g, m.base_color.b);
  EXPECT_NEAR(m.base_color.r, 0.5f, 0.1f);
  std::vector<bool> used(c.skeleton.joint_count(), false);
  for (size_t v = 0; v < nv; ++v) {
    const Vec4& w = m.weights[v];
    ASSERT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-5f) << v;
    for (int k = 0; k < 4; ++k) {
      ASSERT_GE(w[k], 0.0f);
      ASSERT_LT(m.joints[v][k], c.skeleton.joint_count());
      if (w[k] > 0.0f) used[m.joints[v][k]] = true;
    }
    ASSERT_NEAR(glm::length(m.normals[v]), 1.0f, 1e-4f);
  }
  // The body parts carry skin.
  for (const char* name : {"Hips", "Head", "LeftForeArm", "RightHand",
                           "LeftLeg", "RightFoot", "LeftToeBase"})
    EXPECT_TRUE(used[c.skeleton.find(name)]) << name;
  // Triangles wind counter-clockwise seen from the side the normals face.
  size_t wrong = 0;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const Vec3 &a = m.positions[m.indices[t]],
               &b = m.positions[m.indices[t + 1]],
               &d = m.positions[m.indices[t + 2]];
    const Vec3 face = glm::cross(b - a, d - a);
    const Vec3 n = m.normals[m.indices[t]] + m.normals[m.indices[t + 1]] +
                   m.normals[m.indices[t + 2]];
    if (glm::dot(face, n) < 0.0f) ++wrong;
  }
  EXPECT_EQ(wrong, 0u);
}

TEST(BuiltinWalker, SkinningTheRestPoseReturnsTheBindPositions) {
  const Character& c = walker().c;
  const SkinnedMesh& m = *c.mesh;
  std::vector<Mat4> rest(c.skeleton.joint_count());
  ASSERT_TRUE(local_to_model(c.skeleton, c.skeleton.rest, rest).ok());
  float worst = 0.0f;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    Vec4 p(0.0f);
    for (int k = 0; k < 4; ++k) {
      const int j = m.joints[v][k];
      p += m.weights[v][k] *
           (rest[j] * m.inverse_bind[j] * Vec4(m.positions[v], 1.0f));
    }
    worst = std::max(worst, glm::length(Vec3(p) - m.positions[v]));
  }
  EXPECT_LT(worst, 1e-5f);
}

TEST(BuiltinWalker, IsDeterministic) {
  const Character a = make_builtin_walker();
  const Character b = make_builtin_walker();
  ASSERT_EQ(a.clip.locals.size(), b.clip.locals.size());
  for (size_t i = 0; i < a.clip.locals.size(); ++i) {
    ASSERT_EQ(a.clip.locals[i].translation, b.clip.locals[i].translation) << i;
    ASSERT_EQ(a.clip.locals[i].rotation, b.clip.locals[i].rotation) << i;
  }
  EXPECT_EQ(a.mesh->positions, b.mesh->positions);
  EXPECT_EQ(a.mesh->indices, b.mesh->indices);
}

// Gait's own view of the built-in walker (its embedded default): the cycle
// analysis, and the quality of the neutral deformation (no change at all),
// which replays the cycle with Gait's foot locks and IK.
const Result<CycleAnalysis>& gait_analysis() {
  static const Result<CycleAnalysis> analysis = []() -> Result<CycleAnalysis> {
    const Character c = builtin_character();
    const Result<LegMap> legs = detect_leg_map(c.skeleton);
    if (!legs.ok()) return legs.status();
    return analyze_cycle(c, *legs);
  }();
  return analysis;
}

TEST(BuiltinWalkerInGait, AnalysisFindsAHumanStanceAndKeepsTheFeetPlanted) {
  const Result<CycleAnalysis>& a = gait_analysis();
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  SCOPED_TRACE(format_cycle_report(*a));
  const CycleReport& r = a->report;
  for (int s = 0; s < kSideCount; ++s) {
    EXPECT_GE(r.feet[s].stance_fraction, 0.5f)
        << side_name(static_cast<Side>(s));
    EXPECT_LE(r.feet[s].stance_fraction, 0.75f)
        << side_name(static_cast<Side>(s));
  }
  EXPECT_GT(r.double_support_fraction, 0.0f);
  // The analysed cycle plants the feet where the walker does: over each run
  // of Supporting (where Gait locks the ankle), the ankle stays within 1 cm
  // of where it was when the run began. (The runs begin one frame after the
  // heel strike, while the heel still rolls the ankle ~5 mm forward.)
  const Cycle& c = a->cycle;
  const int n = c.frame_count;
  auto ankle = [&](int s, int f) {
    const int cycle = f / n;
    std::vector<Transform> model(c.joint_count());
    local_to_model_unchecked(c.skeleton.parents, c.frame(f % n), model);
    RootFrame root = c.root[f % n];
    root.x += cycle * (c.root[n].x - c.root[0].x);
    root.z += cycle * (c.root[n].z - c.root[0].z);
    return transform_point(root.to_transform(),
                           model[c.legs.legs[s].foot].translation);
  };
  for (int s = 0; s < kSideCount; ++s) {
    int runs = 0;
    for (int f = 0; f < n; ++f) {
      if (c.phases[s][f] != FootPhase::kSupporting ||
          c.phases[s][(f + n - 1) % n] == FootPhase::kSupporting)
        continue;
      ++runs;
      const Vec3 lock = ankle(s, f);
      float drift = 0.0f;
      for (int g = f; g < f + n && c.phases[s][g % n] == FootPhase::kSupporting;
           ++g)
        drift = std::max(drift, along_ground(ankle(s, g) - lock));
      EXPECT_LT(drift, 0.01f)
          << side_name(static_cast<Side>(s)) << " foot, Supporting from frame "
          << f << ": the analysed cycle moves the planted ankle";
    }
    EXPECT_EQ(runs, 1) << side_name(static_cast<Side>(s));
  }
}

TEST(BuiltinWalkerInGait, NeutralDeformationIsValidWithNoIkError) {
  const Result<CycleAnalysis>& a = gait_analysis();
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  const auto asset = MotionAsset::prepare(a->cycle, QualitySettings{});
  ASSERT_TRUE(asset.ok()) << asset.status().to_string();
  const QualitySample q = evaluate_quality(**asset, DeformParams{});
  EXPECT_TRUE(q.valid()) << discard_reason_name(q.reason) << ": ik_error "
                         << q.ik_error << " m, planted drift "
                         << q.planted_drift << " m, joint jump " << q.joint_jump
                         << " rad, separation " << q.min_separation << " m";
  EXPECT_EQ(q.ik_error, 0.0f);
  EXPECT_EQ(q.quality, 1.0f);
}

TEST(BuiltinWalkerOptions, HeightScalesLengthsAndSpeed) {
  WalkerOptions o;
  o.height = 1.5f;
  const Measured small(o);
  const float ratio = 1.5f / 1.75f;
  EXPECT_NEAR(small.stride() / walker().stride(), ratio, 0.01f);
  const Skeleton& s = small.c.skeleton;
  EXPECT_NEAR(glm::length(s.rest[s.find("LeftLeg")].translation), 0.45f * ratio,
              0.005f);
  for (int i = 0; i < small.n; ++i)
    EXPECT_GE(std::min(small.lowest[0][i], small.lowest[1][i]), -0.002f);
}

TEST(BuiltinWalkerOptions, StrideScaleLengthensTheStepAndKeepsFeetPlanted) {
  WalkerOptions o;
  o.stride_scale = 1.2f;
  const Measured longer(o);
  const float ratio = longer.stride() / walker().stride();
  EXPECT_GT(ratio, 1.08f);
  EXPECT_LT(ratio, 1.3f);
  for (int k = 0; k < 2; ++k) {
    const std::vector<int> frames = longer.mid_stance(k);
    ASSERT_GE(frames.size(), 3u);
    const Vec3 first = longer.world[frames[0]][longer.side[k].foot].translation;
    for (int i : frames) {
      const Vec3 p = longer.world[i][longer.side[k].foot].translation;
      EXPECT_LT(glm::length(Vec2(p.x - first.x, p.z - first.z)), 0.01f);
    }
  }
  o.stride_scale = 0.8f;
  EXPECT_LT(Measured(o).stride(), walker().stride() * 0.92f);
}

TEST(BuiltinWalkerOptions, MoreFramesSampleTheSameCycle) {
  WalkerOptions o;
  o.frames = 74;
  o.fps = 60.0f;  // the same 1.23 s cycle, twice the frames
  const Measured fine(o);
  EXPECT_EQ(fine.n, 74);
  EXPECT_NEAR(fine.stride(), walker().stride(), 0.01f);
  // Even frames are the default walker's frames.
  for (int i = 0; i < walker().n; ++i) {
    EXPECT_NEAR(fine.knee[0][2 * i], walker().knee[0][i], 0.05f) << i;
    EXPECT_NEAR(glm::length(fine.hips(2 * i) - walker().hips(i)), 0.0f, 0.005f)
        << i;
  }
}

void expect_rejected(const WalkerOptions& o, const std::string& field) {
  const Status st = o.validate();
  EXPECT_EQ(st.code(), StatusCode::kOutOfRange);
  EXPECT_NE(st.message().find(field), std::string::npos) << st.message();
  const Result<Character> r = try_make_builtin_walker(o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kOutOfRange);
}

TEST(BuiltinWalkerOptions, DefaultsAreValid) {
  EXPECT_TRUE(WalkerOptions{}.validate().ok());
  EXPECT_TRUE(try_make_builtin_walker(WalkerOptions{}).ok());
}

TEST(BuiltinWalkerOptions, RejectsTooFewFrames) {
  WalkerOptions o;
  o.frames = 7;
  expect_rejected(o, "frames");
}

TEST(BuiltinWalkerOptions, RejectsTooManyFrames) {
  WalkerOptions o;
  o.frames = 1001;
  expect_rejected(o, "frames");
}

TEST(BuiltinWalkerOptions, RejectsNonPositiveFps) {
  WalkerOptions o;
  o.fps = 0.0f;
  expect_rejected(o, "fps");
}

// Below 1 fps a cycle is not a walk (and a tiny fps made the cycle's
// duration infinite: a fuzz finding in the asset loader).
TEST(BuiltinWalkerOptions, RejectsFpsBelowOne) {
  WalkerOptions o;
  o.fps = 0.5f;
  expect_rejected(o, "WalkerOptions.fps must be in [1, 1000]");
}

TEST(BuiltinWalkerOptions, RejectsNanFps) {
  WalkerOptions o;
  o.fps = std::numeric_limits<float>::quiet_NaN();
  expect_rejected(o, "fps");
}

TEST(BuiltinWalkerOptions, RejectsHeightOutOfRange) {
  WalkerOptions o;
  o.height = 0.2f;
  expect_rejected(o, "height");
}

TEST(BuiltinWalkerOptions, RejectsInfiniteHeight) {
  WalkerOptions o;
  o.height = std::numeric_limits<float>::infinity();
  expect_rejected(o, "height");
}

TEST(BuiltinWalkerOptions, RejectsStrideScaleOutOfRange) {
  WalkerOptions o;
  o.stride_scale = 2.0f;
  expect_rejected(o, "stride_scale");
}

TEST(BuiltinWalkerOptions, InvalidFieldsFallBackToDefaults) {
  WalkerOptions o;
  o.frames = -3;
  o.fps = std::numeric_limits<float>::quiet_NaN();
  o.stride_scale = 1.1f;  // valid: kept
  const Character c = make_builtin_walker(o);
  EXPECT_EQ(c.clip.frame_count, 37);
  EXPECT_FLOAT_EQ(c.clip.fps, 30.0f);
  EXPECT_TRUE(c.clip.validate().ok());
  WalkerOptions kept;
  kept.stride_scale = 1.1f;
  const Character expected = make_builtin_walker(kept);
  EXPECT_EQ(c.clip.locals.back().translation,
            expected.clip.locals.back().translation);
}

}  // namespace
}  // namespace gait
