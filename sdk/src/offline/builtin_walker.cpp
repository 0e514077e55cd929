#include "gait/offline/builtin_walker.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "gait/core/fk.h"
#include "gait/core/leg_map.h"

namespace gait {
namespace {

// ---------------------------------------------------------------------------
// Skeleton
// ---------------------------------------------------------------------------

enum Joint : int {
  kHips = 0,
  kSpine,
  kSpine1,
  kNeck,
  kHead,
  kLeftShoulder,
  kLeftArm,
  kLeftForeArm,
  kLeftHand,
  kRightShoulder,
  kRightArm,
  kRightForeArm,
  kRightHand,
  kLeftUpLeg,
  kLeftLeg,
  kLeftFoot,
  kLeftToeBase,
  kRightUpLeg,
  kRightLeg,
  kRightFoot,
  kRightToeBase,
  kJointCount,
};

struct JointSpec {
  const char* name;
  int parent;
  Vec3 offset;  // rest offset from the parent (m, for a 1.75 m human)
};

// Rest pose: standing straight, arms hanging down, all rest rotations the
// identity, so a local rotation is directly the joint angle. Heights for
// 1.75 m: hip joints 0.96 m, shoulders 1.42 m, elbows 1.12 m, wrists 0.87 m,
// base of the skull 1.57 m, top of the head ~1.75 m.
constexpr float kRefHeight = 1.75f;
const std::array<JointSpec, kJointCount> kJoints = {{
    {"Hips", kNoJoint, {0.0f, 1.00f, 0.0f}},
    {"Spine", kHips, {0.0f, 0.10f, 0.0f}},
    {"Spine1", kSpine, {0.0f, 0.17f, 0.0f}},
    {"Neck", kSpine1, {0.0f, 0.20f, 0.0f}},
    {"Head", kNeck, {0.0f, 0.10f, 0.0f}},
    {"LeftShoulder", kSpine1, {0.03f, 0.15f, 0.0f}},
    {"LeftArm", kLeftShoulder, {0.15f, 0.0f, 0.0f}},
    {"LeftForeArm", kLeftArm, {0.0f, -0.30f, 0.0f}},
    {"LeftHand", kLeftForeArm, {0.0f, -0.25f, 0.0f}},
    {"RightShoulder", kSpine1, {-0.03f, 0.15f, 0.0f}},
    {"RightArm", kRightShoulder, {-0.15f, 0.0f, 0.0f}},
    {"RightForeArm", kRightArm, {0.0f, -0.30f, 0.0f}},
    {"RightHand", kRightForeArm, {0.0f, -0.25f, 0.0f}},
    // Thigh 0.45 m, shin 0.43 m, ankle 0.08 m above the sole; the toe joint
    // (ball of the foot) 0.14 m ahead of the ankle, 0.025 m above the sole.
    {"LeftUpLeg", kHips, {0.09f, -0.04f, 0.0f}},
    {"LeftLeg", kLeftUpLeg, {0.0f, -0.45f, 0.0f}},
    {"LeftFoot", kLeftLeg, {0.0f, -0.43f, 0.0f}},
    {"LeftToeBase", kLeftFoot, {0.0f, -0.055f, 0.14f}},
    {"RightUpLeg", kHips, {-0.09f, -0.04f, 0.0f}},
    {"RightLeg", kRightUpLeg, {0.0f, -0.45f, 0.0f}},
    {"RightFoot", kRightLeg, {0.0f, -0.43f, 0.0f}},
    {"RightToeBase", kRightFoot, {0.0f, -0.055f, 0.14f}},
}};

Skeleton make_skeleton(float k) {
  Skeleton s;
  for (const JointSpec& j : kJoints) {
    s.names.emplace_back(j.name);
    s.parents.push_back(j.parent);
    Transform t;
    t.translation = j.offset * k;
    s.rest.push_back(t);
  }
  return s;
}

// ---------------------------------------------------------------------------
// Gait curves
// ---------------------------------------------------------------------------

// C2 periodic cubic spline through (phase, value) keys; phase in [0, 1),
// increasing; the curve repeats with period 1, so the cycle loops seamlessly.
class PeriodicSpline {
 public:
  PeriodicSpline(std::initializer_list<std::pair<double, double>> keys) {
    for (const auto& [x, y] : keys) {
      x_.push_back(x);
      y_.push_back(y);
    }
    const int n = static_cast<int>(x_.size());
    auto h = [&](int i) {  // interval i: from knot i to knot i+1 (cyclic)
      const int j = (i + 1) % n;
      return j == 0 ? x_[0] + 1.0 - x_[i] : x_[j] - x_[i];
    };
    // Cyclic tridiagonal system for the second derivatives, solved densely
    // (a dozen unknowns).
    std::vector<std::vector<double>> a(n, std::vector<double>(n + 1, 0.0));
    for (int i = 0; i < n; ++i) {
      const int ip = (i + n - 1) % n, in = (i + 1) % n;
      const double h0 = h(ip), h1 = h(i);
      a[i][ip] += h0 / 6.0;
      a[i][i] += (h0 + h1) / 3.0;
      a[i][in] += h1 / 6.0;
      a[i][n] = (y_[in] - y_[i]) / h1 - (y_[i] - y_[ip]) / h0;
    }
    for (int c = 0; c < n; ++c) {
      int piv = c;
      for (int r = c + 1; r < n; ++r)
        if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
      std::swap(a[c], a[piv]);
      for (int r = 0; r < n; ++r) {
        if (r == c) continue;
        const double f = a[r][c] / a[c][c];
        for (int k = c; k <= n; ++k) a[r][k] -= f * a[c][k];
      }
    }
    for (int i = 0; i < n; ++i) m_.push_back(a[i][n] / a[i][i]);
  }

  double operator()(double t) const {
    t -= std::floor(t);
    const int n = static_cast<int>(x_.size());
    int i = n - 1;
    for (int k = 0; k + 1 < n; ++k)
      if (t < x_[k + 1]) {
        i = k;
        break;
      }
    if (t < x_[0]) {  // before the first knot: the wrap-around interval
      i = n - 1;
      t += 1.0;
    }
    const int j = (i + 1) % n;
    const double x1 = j == 0 ? x_[0] + 1.0 : x_[j];
    const double hh = x1 - x_[i];
    const double A = (x1 - t) / hh, B = 1.0 - A;
    return A * y_[i] + B * y_[j] +
           ((A * A * A - A) * m_[i] + (B * B * B - B) * m_[j]) * hh * hh / 6.0;
  }

 private:
  std::vector<double> x_, y_, m_;
};

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

// Sagittal angles of the left leg over one cycle (degrees; phase 0 = left
// heel strike, opposite strike 0.5, toe-off ~0.61), after Winter's
// normal-cadence data and Perry's phase descriptions. The keys were tuned so
// that, on this skeleton, the two feet meet the ground together in double
// support (small push-off corrections), the swing foot clears the ground by
// ~1.7 cm and the stride comes out ~1.44 m.
// Hip flexion (+) of the thigh relative to the pelvis: ~32 at heel strike,
// ~-12 (extension) late in stance, 34 peak late in swing. The pelvis' anterior
// tilt (kPelvisTilt) makes the thigh +21 .. -23 deg against the vertical.
const PeriodicSpline& hip_curve() {
  static const PeriodicSpline s{
      {0.00, 32.0}, {0.06, 31.0}, {0.12, 28.0},  {0.20, 20.0},  {0.30, 9.5},
      {0.40, -1.0}, {0.47, -8.5}, {0.52, -12.5}, {0.57, -10.0}, {0.62, -1.5},
      {0.70, 12.0}, {0.78, 25.0}, {0.86, 32.5},  {0.92, 34.0}};
  return s;
}
// Knee flexion (+): 4 at heel strike, ~18 loading response, ~5 late in mid
// stance, ~32 at toe-off, ~62 peak in swing.
const PeriodicSpline& knee_curve() {
  static const PeriodicSpline s{
      {0.00, 4.0},  {0.06, 11.0}, {0.13, 17.5},  {0.22, 14.0}, {0.30, 9.0},
      {0.38, 5.5},  {0.46, 4.5},  {0.51, 6.5},   {0.56, 13.0}, {0.59, 23.0},
      {0.62, 35.0}, {0.66, 47.0}, {0.715, 61.0}, {0.77, 60.0}, {0.83, 45.0},
      {0.90, 19.0}, {0.95, 5.0}};
  return s;
}
// Ankle dorsiflexion (+) / plantarflexion (-): 0 at heel strike, ~-6 after
// it, ~+11 late in stance, ~-17 at toe-off, slightly dorsiflexed in mid swing
// for toe clearance. In mid stance the ankle is replaced by the angle that
// keeps the sole flat (see WalkModel::angles), within ~4 deg of these keys.
const PeriodicSpline& ankle_curve() {
  static const PeriodicSpline s{
      {0.00, 0.0},  {0.07, -6.0}, {0.15, -1.0}, {0.25, 4.0},   {0.35, 7.5},
      {0.45, 11.0}, {0.51, 7.5},  {0.56, -0.5}, {0.62, -16.0}, {0.66, -16.5},
      {0.72, -6.0}, {0.80, 5.5},  {0.86, 6.0},  {0.93, 2.5}};
  return s;
}
// Pelvic obliquity (+ = the right, swinging side drops), ~5 deg in the left
// loading response; the second half mirrors the first.
const PeriodicSpline& obliquity_curve() {
  static const PeriodicSpline s{
      {0.00, 0.0}, {0.12, 5.0},  {0.22, 2.5},  {0.32, 0.8},  {0.40, 0.2},
      {0.50, 0.0}, {0.62, -5.0}, {0.72, -2.5}, {0.82, -0.8}, {0.90, -0.2}};
  return s;
}

constexpr double kPelvisTilt = 11.0;   // anterior pelvic tilt (deg), constant
constexpr double kPelvisYaw = 4.0;     // +-deg, left hip forward at left strike
constexpr double kTrunkLean = 3.0;     // forward lean of the thorax (deg)
constexpr double kTrunkCounter = 0.6;  // thorax yaw = -0.6 * pelvis yaw
constexpr double kAdductionMean =
    2.0;  // leg adduction (deg): feet ~12 cm apart
constexpr double kAdductionSwing = 1.5;  // more in mid stance: the pelvis sways
constexpr double kShoulderMean =
    -3.0;  // shoulder flexion (deg) mean, amplitude
constexpr double kShoulderAmp = 15.0;
constexpr double kElbowMean = 18.0;  // elbow flexion (deg)
constexpr double kElbowAmp = 8.0;
constexpr double kArmAbduction = 7.0;  // keeps the hands clear of the hips
constexpr double kHipMid = 11.0;       // mid-range of the hip curve (deg)

Quat axis_angle(double deg, const Vec3& axis) {
  return glm::angleAxis(static_cast<float>(deg * kDeg), axis);
}
// Sagittal rotation, positive = the far end of a downward segment swings
// forward (+Z) and a forward segment's tip rises: flexion of hip and shoulder,
// dorsiflexion of the ankle, extension of the toes, flexion of the elbow.
Quat swing_forward(double deg) { return axis_angle(deg, Vec3(-1, 0, 0)); }
// Knee flexion: the shank swings backward.
Quat swing_backward(double deg) { return axis_angle(deg, Vec3(1, 0, 0)); }
Quat yaw_deg(double deg) { return axis_angle(deg, Vec3(0, 1, 0)); }
// Rotation about +Z: moves -X down and +X up.
Quat roll_deg(double deg) { return axis_angle(deg, Vec3(0, 0, 1)); }

// Mirror through the sagittal plane (x -> -x).
Quat mirror(const Quat& q) { return Quat(q.w, q.x, -q.y, -q.z); }

double wrap01(double t) { return t - std::floor(t); }

// ---------------------------------------------------------------------------
// Body mesh: one capsule per bone
// ---------------------------------------------------------------------------

struct CapsuleSpec {
  int joint;
  int blend_parent;  // kNoJoint: rigid
  Vec3 a, b;         // axis end points, rest model space (m, 1.75 m human)
  Vec3 hint_u;       // the cross-section's first axis, roughly
  float ru, rv;      // cross-section radii at a
  float taper;       // radii at b = radii at a * taper
  float cap0, cap1;  // lengths of the end caps along the axis
  float blend;       // half-width of the blend zone around a (m)
};

// clang-format off
const std::vector<CapsuleSpec>& capsule_specs() {
  const Vec3 x(1, 0, 0), z(0, 0, 1);
  static const std::vector<CapsuleSpec> kSpecs = {
      {kHips, kNoJoint, {0, 0.94f, 0}, {0, 1.06f, 0}, x, 0.155f, 0.11f, 1.0f, 0.07f, 0.04f, 0},
      {kSpine, kHips, {0, 1.10f, 0}, {0, 1.22f, 0}, x, 0.14f, 0.10f, 1.0f, 0.04f, 0.04f, 0.05f},
      {kSpine1, kSpine, {0, 1.28f, 0.005f}, {0, 1.40f, 0}, x, 0.165f, 0.11f, 1.0f, 0.05f, 0.06f, 0.05f},
      {kNeck, kSpine1, {0, 1.46f, 0}, {0, 1.55f, 0}, x, 0.05f, 0.05f, 1.0f, 0.03f, 0.03f, 0.03f},
      {kHead, kNoJoint, {0, 1.65f, 0.015f}, {0, 1.66f, 0.015f}, x, 0.08f, 0.095f, 1.0f, 0.095f, 0.095f, 0},
      {kLeftShoulder, kNoJoint, {0.04f, 1.42f, 0}, {0.17f, 1.42f, 0}, z, 0.045f, 0.04f, 1.0f, 0.04f, 0.04f, 0},
      {kLeftArm, kLeftShoulder, {0.185f, 1.42f, 0}, {0.185f, 1.13f, 0}, x, 0.045f, 0.045f, 0.85f, 0.045f, 0.04f, 0.04f},
      {kLeftForeArm, kLeftArm, {0.185f, 1.12f, 0}, {0.185f, 0.89f, 0}, x, 0.04f, 0.04f, 0.75f, 0.04f, 0.03f, 0.04f},
      {kLeftHand, kLeftForeArm, {0.185f, 0.86f, 0}, {0.185f, 0.74f, 0}, x, 0.02f, 0.045f, 1.0f, 0.02f, 0.04f, 0.02f},
      {kLeftUpLeg, kHips, {0.09f, 0.96f, 0}, {0.09f, 0.52f, 0}, x, 0.075f, 0.075f, 0.68f, 0.06f, 0.05f, 0.06f},
      {kLeftLeg, kLeftUpLeg, {0.09f, 0.50f, 0}, {0.09f, 0.12f, 0}, x, 0.055f, 0.055f, 0.7f, 0.05f, 0.035f, 0.05f},
      // Feet and toes are rigid: blending them would let a bent toe's
      // vertices sink below the sole. Their lowest points touch y = 0.
      {kLeftFoot, kNoJoint, {0.09f, 0.04f, -0.025f}, {0.09f, 0.04f, 0.125f}, x, 0.045f, 0.04f, 1.0f, 0.035f, 0.03f, 0},
      {kLeftToeBase, kNoJoint, {0.09f, 0.022f, 0.155f}, {0.09f, 0.022f, 0.18f}, x, 0.043f, 0.022f, 1.0f, 0.02f, 0.025f, 0},
  };
  return kSpecs;
}
// clang-format on

int mirror_joint(int j) {
  if (j >= kLeftShoulder && j <= kLeftHand) return j + 4;
  if (j >= kLeftUpLeg && j <= kLeftToeBase) return j + 4;
  return j;
}

bool is_left(int j) {
  return (j >= kLeftShoulder && j <= kLeftHand) ||
         (j >= kLeftUpLeg && j <= kLeftToeBase);
}

// Every capsule, the left ones mirrored to the right, scaled by k.
std::vector<CapsuleSpec> all_capsules(float k) {
  std::vector<CapsuleSpec> out;
  for (const CapsuleSpec& c : capsule_specs()) {
    CapsuleSpec s = c;
    s.a *= k, s.b *= k, s.ru *= k, s.rv *= k, s.cap0 *= k, s.cap1 *= k,
        s.blend *= k;
    out.push_back(s);
    if (is_left(c.joint)) {
      CapsuleSpec m = s;
      m.joint = mirror_joint(c.joint);
      m.blend_parent =
          c.blend_parent == kNoJoint ? kNoJoint : mirror_joint(c.blend_parent);
      m.a.x = -m.a.x, m.b.x = -m.b.x, m.hint_u.x = -m.hint_u.x;
      out.push_back(m);
    }
  }
  return out;
}

struct CapsuleFrame {
  Vec3 axis, u, v;
  float length;
};

CapsuleFrame frame_of(const CapsuleSpec& c) {
  CapsuleFrame f;
  const Vec3 d = c.b - c.a;
  f.length = glm::length(d);
  f.axis = d / f.length;
  f.u = glm::normalize(c.hint_u - f.axis * glm::dot(c.hint_u, f.axis));
  f.v = glm::cross(f.axis, f.u);
  return f;
}

// One ring of a capsule: distance along the axis from a, the radial factor
// (0 at a pole) and which part it belongs to.
struct Ring {
  float h;
  float rho;
  int part;  // 0: cap at a, 1: cylinder, 2: cap at b
};

constexpr int kCapRings = 5;       // per cap, pole excluded
constexpr int kCylinderRings = 6;  // intervals along the cylinder
constexpr int kSegments = 16;      // around; a multiple of 4, so the bottom
                                   // meridian (phi = 270 deg) is a vertex line

std::vector<Ring> rings_of(const CapsuleSpec& c, float length) {
  std::vector<Ring> r;
  const double half_pi = 0.5 * 3.14159265358979323846;
  r.push_back({-c.cap0, 0.0f, 0});
  for (int i = 1; i <= kCapRings; ++i) {
    const double b = half_pi * i / kCapRings;
    r.push_back({static_cast<float>(-c.cap0 * std::cos(b)),
                 static_cast<float>(std::sin(b)), 0});
  }
  for (int i = 1; i < kCylinderRings; ++i)
    r.push_back({length * i / kCylinderRings, 1.0f, 1});
  for (int i = kCapRings; i >= 1; --i) {
    const double b = half_pi * i / kCapRings;
    r.push_back({static_cast<float>(length + c.cap1 * std::cos(b)),
                 static_cast<float>(std::sin(b)), 2});
  }
  r.push_back({length + c.cap1, 0.0f, 2});
  return r;
}

struct SurfacePoint {
  Vec3 position, normal;
  float h;  // along the axis from a
};

SurfacePoint surface(const CapsuleSpec& c, const CapsuleFrame& f,
                     const Ring& ring, float phi) {
  const float cp = std::cos(phi), sp = std::sin(phi);
  // Radii along the axis: at a for cap 0, at b for cap 1, tapered between.
  const float g = (c.taper - 1.0f) / f.length;  // d(scale)/dh
  const float hh = std::clamp(ring.h, 0.0f, f.length);
  const float scale = 1.0f + g * hh;
  const float ru = c.ru * scale, rv = c.rv * scale;
  SurfacePoint p;
  p.h = ring.h;
  p.position =
      c.a + f.axis * ring.h + ring.rho * (ru * cp * f.u + rv * sp * f.v);
  Vec3 n;
  if (ring.part == 1) {
    n = (cp / ru) * f.u + (sp / rv) * f.v - f.axis * (g / scale);
  } else {
    // Ellipsoidal cap with semi-axes (ru, rv, cap length).
    const float cap = ring.part == 0 ? c.cap0 : c.cap1;
    const float dh = ring.part == 0 ? ring.h : ring.h - f.length;
    n = f.axis * (dh / (cap * cap)) +
        ring.rho * ((cp / ru) * f.u + (sp / rv) * f.v);
  }
  p.normal = glm::normalize(n);
  return p;
}

float smoothstep01(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

// Points of the sole (bottom meridian of the foot and toe capsules) in the
// frame of their bone: the candidates for the foot's ground contact.
struct ContactPoint {
  int joint;
  Vec3 local;  // in the bone's frame
};

std::vector<ContactPoint> sole_points(const Skeleton& skeleton, float k,
                                      Side side) {
  std::vector<Transform> model(skeleton.joint_count());
  local_to_model_unchecked(skeleton.parents, skeleton.rest, model);
  const int foot = side == Side::kLeft ? kLeftFoot : kRightFoot;
  std::vector<ContactPoint> out;
  for (const CapsuleSpec& c : all_capsules(k)) {
    if (c.joint != foot && c.joint != foot + 1) continue;
    const CapsuleFrame f = frame_of(c);
    // The bottom meridian: where the cross-section's v axis points down
    // (mirrored capsules have v flipped).
    const float phi =
        static_cast<float>((f.v.y < 0.0f ? 0.5 : 1.5) * 3.14159265358979323846);
    for (const Ring& ring : rings_of(c, f.length)) {
      const SurfacePoint p = surface(c, f, ring, phi);
      // Rest rotations are the identity: the bone frame is a translation.
      out.push_back({c.joint, p.position - model[c.joint].translation});
    }
  }
  return out;
}

// ---------------------------------------------------------------------------
// The walk: prescribed angles, contact-consistent push-off, pose
// ---------------------------------------------------------------------------

// Phase (of a leg's own cycle) of the opposite heel strike and of toe-off:
// the leg's pre-swing, the second double support.
constexpr double kOppositeStrike = 0.50;
constexpr double kToeOff = 0.605;
// Push-off: between these phases the trailing leg's ankle and knee are
// corrected (smallest change) so its toes stay on the ground with the leading
// foot; the correction fades in and out at both ends. Prescribed curves alone
// leave the two feet up to ~2 cm apart in height here.
constexpr double kPushOffIn0 = 0.44, kPushOffPull0 = 0.46;
constexpr double kPushOffOut0 = 0.565, kPushOffOut1 = 0.615;
// Foot flat from loading response to heel rise (phases of the leg's cycle).
constexpr double kFootFlat0 = 0.06, kFootFlat1 = 0.12;
constexpr double kHeelRise0 = 0.28, kHeelRise1 = 0.38;
// Toes: flat on the ground in push-off, relaxing after toe-off, and raised a
// little in swing (extensor tone), which helps the toe clearance.
constexpr double kToeRelaxStart = 0.64, kToeRelaxLength = 0.14;
constexpr double kSwingToeLift = 20.0;  // deg, peak at mid swing
constexpr double kToeSoftness = 1.5;    // deg

double smooth01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// Prescribed sagittal angles of one leg (deg) at its own phase t.
struct LegAngles {
  double hip, knee, ankle, adduction;
};

// World orientations of one leg's segments.
struct LegTargets {
  Quat thigh, shank, foot, toe;
};

// Joint positions relative to the hips (world orientation, hips at 0).
struct LegChain {
  LegTargets r;
  Vec3 hip, knee, ankle, toe;
};

class WalkModel {
 public:
  WalkModel(float k, float stride_scale)
      : skeleton_(make_skeleton(k)), stride_scale_(stride_scale) {
    for (int s = 0; s < kSideCount; ++s) {
      sole_[s] = sole_points(skeleton_, k, static_cast<Side>(s));
    }
  }

  const Skeleton& skeleton() const { return skeleton_; }

  static double pelvis_yaw(double t) {
    return -kPelvisYaw * std::cos(kTwoPi * t);
  }

  // Pelvis world orientation at phase t (left heel strike at 0).
  static Quat pelvis(double t) {
    return yaw_deg(pelvis_yaw(t)) * roll_deg(obliquity_curve()(t)) *
           axis_angle(kPelvisTilt,
                      Vec3(1, 0, 0));  // anterior tilt: top forward
  }

  LegAngles angles(double t) const {
    LegAngles a;
    a.hip = kHipMid + stride_scale_ * (hip_curve()(t) - kHipMid);
    a.knee = knee_curve()(t);
    a.ankle = ankle_curve()(t);
    // Mid stance: the ankle takes whatever keeps the sole flat on the ground
    // (foot pitch 0), so the planted foot neither rocks nor slides; this stays
    // within a few degrees of the clinical curve.
    const double flat =
        smooth01((t - kFootFlat0) / (kFootFlat1 - kFootFlat0)) *
        (1.0 - smooth01((t - kHeelRise0) / (kHeelRise1 - kHeelRise0)));
    a.ankle += flat * (a.knee - a.hip + kPelvisTilt - a.ankle);
    a.adduction =
        kAdductionMean + kAdductionSwing * std::cos(kTwoPi * (t - 0.25));
    return a;
  }

  // Left-leg segment orientations for angles at the leg's phase t. The leg
  // does not follow the pelvis' yaw and roll (the hip joint absorbs them),
  // so a planted foot does not turn or roll with the pelvis.
  static LegTargets left_targets(const LegAngles& a, double t) {
    const double thigh_pitch = a.hip - kPelvisTilt;  // thigh against vertical
    const double foot_pitch = thigh_pitch - a.knee + a.ankle;  // toe up (+)
    LegTargets l;
    // Adduction brings the left foot toward the midline (-X): about -Z.
    l.thigh =
        axis_angle(a.adduction, Vec3(0, 0, -1)) * swing_forward(thigh_pitch);
    l.shank = l.thigh * swing_backward(a.knee);
    // The sole stays level across (no roll): the subtalar joint takes the
    // adduction.
    l.foot = swing_forward(foot_pitch);
    // Toes flat while the heel is up: about max(0, -foot_pitch), rounded
    // (softplus, ~1 deg at a level sole) so the toe angle has no kink.
    const double x = -foot_pitch / kToeSoftness;
    double toe = kToeSoftness * (x > 20.0 ? x : std::log1p(std::exp(x)));
    if (t > kToeRelaxStart)
      toe *=
          0.5 +
          0.5 * std::cos(3.14159265358979323846 *
                         std::min(1.0, (t - kToeRelaxStart) / kToeRelaxLength));
    if (t > kToeOff) {
      const double s =
          std::sin(3.14159265358979323846 * (t - kToeOff) / (1.0 - kToeOff));
      toe += kSwingToeLift * s * s;
    }
    l.toe = l.foot * swing_forward(toe);
    return l;
  }

  LegChain chain(Side side, const Quat& pelvis_w, const LegAngles& a,
                 double t) const {
    LegChain c;
    c.r = left_targets(a, t);
    const int up = side == Side::kLeft ? kLeftUpLeg : kRightUpLeg;
    if (side == Side::kRight)
      c.r = {mirror(c.r.thigh), mirror(c.r.shank), mirror(c.r.foot),
             mirror(c.r.toe)};
    c.hip = pelvis_w * skeleton_.rest[up].translation;
    c.knee = c.hip + c.r.thigh * skeleton_.rest[up + 1].translation;
    c.ankle = c.knee + c.r.shank * skeleton_.rest[up + 2].translation;
    c.toe = c.ankle + c.r.foot * skeleton_.rest[up + 3].translation;
    return c;
  }

  // Lowest sole point of a leg relative to the hips: its index and height.
  std::pair<int, float> lowest(Side side, const LegChain& c) const {
    const auto& pts = sole_[static_cast<int>(side)];
    int best = 0;
    float y = 1e30f;
    for (size_t i = 0; i < pts.size(); ++i) {
      const float py = sole_point(c, pts[i]).y;
      if (py < y) y = py, best = static_cast<int>(i);
    }
    return {best, y};
  }

  Vec3 sole_point(Side side, const LegChain& c, int i) const {
    return sole_point(c, sole_[static_cast<int>(side)][i]);
  }

  // Both legs at phase t; in push-off the trailing leg's ankle and knee are
  // corrected so its toes stay on the ground while the leading foot is down.
  void legs(double t, LegChain out[kSideCount]) const {
    const Quat pelvis_w = pelvis(t);
    double phase[kSideCount] = {wrap01(t), wrap01(t + 0.5)};
    LegAngles a[kSideCount] = {angles(phase[0]), angles(phase[1])};
    for (int s = 0; s < kSideCount; ++s)
      out[s] = chain(static_cast<Side>(s), pelvis_w, a[s], phase[s]);
    for (int s = 0; s < kSideCount; ++s) {
      const double p = phase[s];
      const double fade_out =
          1.0 - smooth01((p - kPushOffOut0) / (kPushOffOut1 - kPushOffOut0));
      // Keeping the toes down (when the leading foot is lower) fades in from
      // kPushOffIn0, pulling the body down onto a leading foot still in the
      // air from kPushOffPull0; both are full by the opposite heel strike, so
      // the switch between them (where the feet are level and the correction
      // is 0) is smooth in value and rate.
      const double w_keep =
          smooth01((p - kPushOffIn0) / (kOppositeStrike - kPushOffIn0)) *
          fade_out;
      const double w_pull =
          smooth01((p - kPushOffPull0) / (kOppositeStrike - kPushOffPull0)) *
          fade_out;
      if (w_keep <= 0.0) continue;
      const Side side = static_cast<Side>(s), other = static_cast<Side>(1 - s);
      const float ground = lowest(other, out[1 - s]).second;
      // Smallest change of ankle and knee (deg) that puts the trailing sole
      // on the ground: Gauss-Newton on the height, numerical gradient.
      auto height = [&](double da, double dk) {
        LegAngles b = a[s];
        b.ankle += da;
        b.knee += dk;
        return static_cast<double>(
            lowest(side, chain(side, pelvis_w, b, p)).second);
      };
      double da = 0.0, dk = 0.0;
      for (int it = 0; it < 10; ++it) {
        const double e = height(da, dk) - ground;
        if (std::abs(e) < 1e-5) break;
        const double h = 0.25;
        const double ga = (height(da + h, dk) - height(da - h, dk)) / (2.0 * h);
        const double gk = (height(da, dk + h) - height(da, dk - h)) / (2.0 * h);
        const double g2 = ga * ga + gk * gk;
        if (g2 < 1e-14) break;
        da = std::clamp(da - e * ga / g2, -40.0, 40.0);
        dk = std::clamp(dk - e * gk / g2, -40.0, 40.0);
      }
      const double w = lowest(side, out[s]).second > ground ? w_keep : w_pull;
      LegAngles b = a[s];
      b.ankle += w * da;
      b.knee += w * dk;
      out[s] = chain(side, pelvis_w, b, p);
    }
  }

  // Share of the left foot in supporting the body horizontally: 1 in left
  // single support, 0 in left swing, smooth across the double supports.
  static float left_support(double t) {
    t = wrap01(t);
    const double ds = kToeOff - kOppositeStrike;
    if (t < ds) return static_cast<float>(smooth01(t / ds));
    if (t < kOppositeStrike) return 1.0f;
    if (t < kToeOff)
      return static_cast<float>(1.0 - smooth01((t - kOppositeStrike) / ds));
    return 0.0f;
  }

  // Left arm local rotations (shoulder relative to the clavicle, elbow).
  // The left arm swings forward with the right leg (peak at 0.5).
  static std::pair<Quat, Quat> left_arm(double t) {
    const double c = std::cos(kTwoPi * t);
    const double shoulder = kShoulderMean - kShoulderAmp * c;
    const double elbow = kElbowMean - kElbowAmp * c;
    // Abduction of the left arm moves the hand toward +X: about +Z.
    return {roll_deg(kArmAbduction) * swing_forward(shoulder),
            swing_forward(elbow)};
  }

  // Local transforms at phase t; translations are the rest offsets (the
  // caller sets the hips' translation).
  void pose(double t, std::vector<Transform>& local) const {
    local = skeleton_.rest;
    const Quat pelvis_w = pelvis(t);
    local[kHips].rotation = pelvis_w;

    // Spine: the thorax counter-rotates against the pelvis and stays upright
    // and level; the head looks straight ahead.
    const Quat trunk_w = yaw_deg(-kTrunkCounter * pelvis_yaw(t)) *
                         axis_angle(kTrunkLean, Vec3(1, 0, 0));
    const Quat spine_w = glm::slerp(pelvis_w, trunk_w, 0.5f);
    const Quat head_w(1, 0, 0, 0);
    const Quat neck_w = glm::slerp(trunk_w, head_w, 0.5f);
    local[kSpine].rotation = glm::normalize(glm::inverse(pelvis_w) * spine_w);
    local[kSpine1].rotation = glm::normalize(glm::inverse(spine_w) * trunk_w);
    local[kNeck].rotation = glm::normalize(glm::inverse(trunk_w) * neck_w);
    local[kHead].rotation = glm::normalize(glm::inverse(neck_w) * head_w);

    const auto [ls, le] = left_arm(wrap01(t));
    const auto [rs, re] = left_arm(wrap01(t + 0.5));
    local[kLeftArm].rotation = ls;
    local[kLeftForeArm].rotation = le;
    local[kRightArm].rotation = mirror(rs);
    local[kRightForeArm].rotation = mirror(re);

    LegChain c[kSideCount];
    legs(t, c);
    for (int s = 0; s < kSideCount; ++s) {
      const int up = s == 0 ? kLeftUpLeg : kRightUpLeg;
      const LegTargets& r = c[s].r;
      local[up].rotation = glm::normalize(glm::inverse(pelvis_w) * r.thigh);
      local[up + 1].rotation = glm::normalize(glm::inverse(r.thigh) * r.shank);
      local[up + 2].rotation = glm::normalize(glm::inverse(r.shank) * r.foot);
      local[up + 3].rotation = glm::normalize(glm::inverse(r.foot) * r.toe);
    }
  }

 private:
  static Vec3 sole_point(const LegChain& c, const ContactPoint& p) {
    const bool on_toe = p.joint == kLeftToeBase || p.joint == kRightToeBase;
    return on_toe ? c.toe + c.r.toe * p.local : c.ankle + c.r.foot * p.local;
  }

  Skeleton skeleton_;
  float stride_scale_;
  std::vector<ContactPoint> sole_[kSideCount];
};

// ---------------------------------------------------------------------------
// Root motion from the kinematics
// ---------------------------------------------------------------------------

// Substeps per frame for integrating the root; even, so that half a cycle is
// a whole number of substeps and the two halves mirror each other (no lateral
// drift per cycle, up to rounding).
constexpr int kSubsteps = 8;

// Hips translation for each frame: horizontal velocity = minus the velocity,
// relative to the hips, of the supporting feet's lowest sole points (rolling
// contact; blended across double support), so the stance foot does not slide;
// height so the lowest sole point of either foot touches y = 0.
std::vector<Vec3> solve_root(const WalkModel& model, int frames) {
  const int m_count = frames * kSubsteps;
  std::vector<Vec3> hips;
  Vec2 xz(0.0f);
  LegChain cur[kSideCount], next[kSideCount];
  model.legs(0.0, cur);
  for (int m = 0; m < m_count; ++m) {
    const double t = static_cast<double>(m) / m_count;
    const auto l = model.lowest(Side::kLeft, cur[0]);
    const auto r = model.lowest(Side::kRight, cur[1]);
    if (m % kSubsteps == 0)
      hips.emplace_back(xz.x, -std::min(l.second, r.second), xz.y);
    model.legs(static_cast<double>(m + 1) / m_count, next);
    const float w = WalkModel::left_support(t + 0.5 / m_count);
    const Vec3 dl = model.sole_point(Side::kLeft, next[0], l.first) -
                    model.sole_point(Side::kLeft, cur[0], l.first);
    const Vec3 dr = model.sole_point(Side::kRight, next[1], r.first) -
                    model.sole_point(Side::kRight, cur[1], r.first);
    const Vec3 d = w * dl + (1.0f - w) * dr;
    xz -= Vec2(d.x, d.z);
    cur[0] = next[0];
    cur[1] = next[1];
  }
  return hips;
}

SkinnedMesh make_mesh(const Skeleton& skeleton, float k) {
  SkinnedMesh mesh;
  mesh.base_color = Vec4(0.5f, 0.5f, 0.5f, 1.0f);  // mid-grey
  std::vector<Transform> model(skeleton.joint_count());
  local_to_model_unchecked(skeleton.parents, skeleton.rest, model);
  for (const Transform& m : model)
    mesh.inverse_bind.push_back(glm::inverse(to_mat4(m)));

  const double two_pi = kTwoPi;
  for (const CapsuleSpec& c : all_capsules(k)) {
    const CapsuleFrame f = frame_of(c);
    const std::vector<Ring> rings = rings_of(c, f.length);
    const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
    for (const Ring& ring : rings) {
      for (int s = 0; s < kSegments; ++s) {
        const float phi = static_cast<float>(two_pi * s / kSegments);
        const SurfacePoint p = surface(c, f, ring, phi);
        mesh.positions.push_back(p.position);
        mesh.normals.push_back(p.normal);
        if (c.blend_parent == kNoJoint || c.blend <= 0.0f) {
          mesh.joints.emplace_back(c.joint, 0, 0, 0);
          mesh.weights.emplace_back(1.0f, 0.0f, 0.0f, 0.0f);
        } else {
          // Blend with the parent bone across the proximal joint.
          const float w = smoothstep01(0.5f + 0.5f * p.h / c.blend);
          mesh.joints.emplace_back(c.joint, c.blend_parent, 0, 0);
          mesh.weights.emplace_back(w, 1.0f - w, 0.0f, 0.0f);
        }
      }
    }
    auto vid = [&](size_t r, int s) {
      return base + static_cast<uint32_t>(r * kSegments + (s % kSegments));
    };
    auto add_triangle = [&](uint32_t i0, uint32_t i1, uint32_t i2) {
      // Wind counter-clockwise seen from outside (the normals' side).
      const Vec3& p0 = mesh.positions[i0];
      const Vec3 face =
          glm::cross(mesh.positions[i1] - p0, mesh.positions[i2] - p0);
      const Vec3 n = mesh.normals[i0] + mesh.normals[i1] + mesh.normals[i2];
      if (glm::dot(face, n) < 0.0f) std::swap(i1, i2);
      mesh.indices.insert(mesh.indices.end(), {i0, i1, i2});
    };
    for (size_t r = 0; r + 1 < rings.size(); ++r) {
      const bool pole0 = rings[r].rho == 0.0f, pole1 = rings[r + 1].rho == 0.0f;
      for (int s = 0; s < kSegments; ++s) {
        if (!pole0) add_triangle(vid(r, s), vid(r, s + 1), vid(r + 1, s));
        if (!pole1)
          add_triangle(vid(r, s + 1), vid(r + 1, s + 1), vid(r + 1, s));
      }
    }
  }
  return mesh;
}

}  // namespace

Status WalkerOptions::validate() const {
  if (frames < 8 || frames > 1000)
    return {StatusCode::kOutOfRange,
            "WalkerOptions.frames must be in [8, 1000], got " +
                std::to_string(frames)};
  if (!(fps > 0.0f && fps <= 1000.0f))
    return {
        StatusCode::kOutOfRange,
        "WalkerOptions.fps must be in (0, 1000], got " + std::to_string(fps)};
  if (!(height >= 0.5f && height <= 2.5f))
    return {StatusCode::kOutOfRange,
            "WalkerOptions.height must be in [0.5, 2.5] m, got " +
                std::to_string(height)};
  if (!(stride_scale >= 0.5f && stride_scale <= 1.5f))
    return {StatusCode::kOutOfRange,
            "WalkerOptions.stride_scale must be in [0.5, 1.5], got " +
                std::to_string(stride_scale)};
  return Status::Ok();
}

Character make_builtin_walker(const WalkerOptions& options) {
  // Each invalid field falls back to its default (documented in the header).
  const WalkerOptions d;
  WalkerOptions o = d;
  WalkerOptions probe = d;
  probe.frames = options.frames;
  if (probe.validate().ok()) o.frames = options.frames;
  probe = d;
  probe.fps = options.fps;
  if (probe.validate().ok()) o.fps = options.fps;
  probe = d;
  probe.height = options.height;
  if (probe.validate().ok()) o.height = options.height;
  probe = d;
  probe.stride_scale = options.stride_scale;
  if (probe.validate().ok()) o.stride_scale = options.stride_scale;

  const float k = o.height / kRefHeight;
  const WalkModel model(k, o.stride_scale);

  Character c;
  c.name = "builtin_walker";
  c.source = "<builtin>";
  c.clip_name = "walk";
  c.skeleton = model.skeleton();

  const std::vector<Vec3> hips = solve_root(model, o.frames);
  Clip& clip = c.clip;
  clip.fps = o.fps;
  clip.frame_count = o.frames;
  clip.joint_count = kJointCount;
  clip.locals.reserve(static_cast<size_t>(o.frames) * kJointCount);
  std::vector<Transform> local;
  for (int i = 0; i < o.frames; ++i) {
    model.pose(static_cast<double>(i) / o.frames, local);
    local[kHips].translation = hips[i];
    clip.locals.insert(clip.locals.end(), local.begin(), local.end());
  }
  c.mesh = make_mesh(c.skeleton, k);
  return c;
}

Result<Character> try_make_builtin_walker(const WalkerOptions& options) {
  GAIT_RETURN_IF_ERROR(options.validate());
  return make_builtin_walker(options);
}

}  // namespace gait
