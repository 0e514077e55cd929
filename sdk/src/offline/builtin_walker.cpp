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
// heel strike, opposite strike 0.5, toe-off ~0.6), after Winter's
// normal-cadence data and Perry's phase descriptions. The keys were tuned so
// that, on this skeleton, the feet need only small corrections to stay
// planted (see "The walk" below): the swinging heel comes down at about the
// height and speed of the ground, the foot lands with ~9 deg of pitch (so its
// heel rocker moves the ankle ~1.3 cm), the body's speed stays within
// ~0.9-1.35 m/s, the swing foot clears the ground by ~1.7 cm and the stride
// comes out ~1.32 m.
// Hip flexion (+) of the thigh relative to the pelvis: ~31 at heel strike,
// ~-12 (extension) late in stance, ~34 peak late in swing, retracting before
// the strike. The pelvis' anterior tilt (kPelvisTilt) makes the thigh
// +21 .. -22 deg against the vertical.
const PeriodicSpline& hip_curve() {
  static const PeriodicSpline s{
      {0.00, 31.5}, {0.06, 29.5}, {0.12, 25.5},  {0.20, 17.5},  {0.30, 6.5},
      {0.40, -3.0}, {0.47, -8.5}, {0.52, -11.5}, {0.57, -10.0}, {0.62, -1.5},
      {0.70, 12.0}, {0.78, 25.0}, {0.86, 32.5},  {0.92, 33.5}};
  return s;
}
// Knee flexion (+): ~8 at heel strike (it starts to flex just before it,
// which brings the heel to rest), ~18 loading response, ~5 late in mid
// stance, ~30 at toe-off, ~62 peak in swing.
const PeriodicSpline& knee_curve() {
  static const PeriodicSpline s{
      {0.00, 8.5},  {0.06, 13.0}, {0.13, 17.5},  {0.22, 13.0}, {0.30, 7.5},
      {0.38, 5.5},  {0.46, 4.5},  {0.51, 6.5},   {0.56, 13.0}, {0.59, 23.0},
      {0.62, 35.0}, {0.66, 47.0}, {0.715, 61.0}, {0.77, 60.0}, {0.83, 45.0},
      {0.90, 19.0}, {0.95, 4.0}};
  return s;
}
// Ankle dorsiflexion (+) / plantarflexion (-): -4 at heel strike, ~-6 after
// it, ~+11 late in stance, ~-17 at toe-off, slightly dorsiflexed in mid swing
// for toe clearance. From heel strike to heel rise the ankle is replaced by
// the angle that gives the foot its stance pitch (see WalkModel::angles),
// within a few degrees of these keys.
const PeriodicSpline& ankle_curve() {
  static const PeriodicSpline s{
      {0.00, -4.0}, {0.07, -6.0}, {0.15, -1.0}, {0.25, 4.0},   {0.35, 7.5},
      {0.45, 11.0}, {0.51, 7.5},  {0.56, -0.5}, {0.62, -16.0}, {0.66, -16.5},
      {0.72, -6.0}, {0.80, 5.5},  {0.86, 6.0},  {0.93, 1.0}};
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

constexpr double kPelvisTilt = 10.0;   // anterior pelvic tilt (deg), constant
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
// The walk: prescribed angles, planted feet, pose
// ---------------------------------------------------------------------------
//
// Phases below are of a leg's own cycle (0 = its heel strike). Over [0, 0.5)
// the leg is the "anchor": the leading foot of the first double support, then
// the only foot on the ground. The body's horizontal motion is derived from
// its sole rolling on the ground without slip: on the heel until the foot is
// flat, then on the flat foot (the ankle joint stays put), then on the toes
// as the heel rises (the toe joint stays put). Over [0.5, toe-off) the leg
// trails in the second double support: its knee and ankle are solved so that
// its toe joint stays exactly where it was planted, while the other leg
// anchors the body; after toe-off it is released smoothly to its prescribed
// angles. This is how real walking plants the foot, and what Gait's foot
// repair assumes (the ankle locked in mid stance, the foot pivoting about the
// locked toe joint as the heel rises).

// Opposite heel strike, toe-off and the end of the lift-off blend.
constexpr double kOppositeStrike = 0.50;
constexpr double kToeOff = 0.595;
constexpr double kRelease = 0.64;
// Lift-off: the toe joint rises by up to this much (m, for a 1.75 m human)
// above the blend from the planted toe to the prescribed one, so that it
// leaves the ground before it moves along it.
constexpr double kLiftBump = 0.006;
// The knee never straightens past this (deg) when it is solved.
constexpr double kMinKnee = 0.5;
// From here to the opposite heel strike the anchor leg's knee and ankle are
// corrected so that the leading heel touches the ground at exactly
// kOppositeStrike and at rest: the body's height and velocity then carry on
// smoothly when the leading foot takes over. Prescribed curves alone leave the
// feet a few mm apart in height and in speed there.
constexpr double kPullStart = 0.44;
// The foot is flat (sole level) from kFootFlat to kHeelRise0; the heel rises
// over [kHeelRise0, kHeelRise1] into the clinical ankle curve.
constexpr double kFootFlat = 0.08;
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

// Phase of a leg's own cycle at the walk's phase tau (the left heel strikes
// at tau = 0, the right one at 0.5).
double leg_phase(Side side, double tau) {
  return wrap01(tau + (side == Side::kRight ? 0.5 : 0.0));
}
Side other_side(Side side) {
  return side == Side::kLeft ? Side::kRight : Side::kLeft;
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
      : skeleton_(make_skeleton(k)), scale_(k), stride_scale_(stride_scale) {
    for (int s = 0; s < kSideCount; ++s) {
      sole_[s] = sole_points(skeleton_, k, static_cast<Side>(s));
    }
    // The foot's pitch and its rate (deg per unit phase) at heel strike;
    // the rate is limited so the loading response stays monotone (toward
    // level from either side: a very short stride lands the foot flat).
    strike_pitch_ = free_pitch(0.0);
    const double e = 1e-5;
    const double monotone = -3.0 * strike_pitch_ / kFootFlat;
    strike_rate_ = std::clamp((free_pitch(e) - free_pitch(-e)) / (2.0 * e),
                              std::min(monotone, 0.0), std::max(monotone, 0.0));
    for (int s = 0; s < kSideCount; ++s) plan_landing(static_cast<Side>(s));
  }

  const Skeleton& skeleton() const { return skeleton_; }
  float scale() const { return scale_; }  // lengths / those of a 1.75 m human

  static double pelvis_yaw(double tau) {
    return -kPelvisYaw * std::cos(kTwoPi * tau);
  }

  // Pelvis world orientation at phase tau (left heel strike at 0).
  static Quat pelvis(double tau) {
    return yaw_deg(pelvis_yaw(tau)) * roll_deg(obliquity_curve()(tau)) *
           axis_angle(kPelvisTilt,
                      Vec3(1, 0, 0));  // anterior tilt: top forward
  }

  // Foot pitch (deg, toes up +) that the prescribed curves give.
  double free_pitch(double t) const {
    const double hip = kHipMid + stride_scale_ * (hip_curve()(t) - kHipMid);
    return hip - kPelvisTilt - knee_curve()(t) + ankle_curve()(t);
  }

  LegAngles angles(double t) const {
    LegAngles a;
    a.hip = kHipMid + stride_scale_ * (hip_curve()(t) - kHipMid);
    a.knee = knee_curve()(t);
    a.ankle = ankle_curve()(t);
    // In stance the foot's pitch is prescribed and the ankle takes whatever
    // gives it. Loading response: the foot rolls on its heel from the strike
    // down to level by kFootFlat (a cubic that starts with the swing's pitch
    // and rate and never dips below level). Mid stance: level, so the flat
    // foot neither rocks nor slides. Then the heel rises into the clinical
    // curve (pivoting on the toes). This stays within a few degrees of the
    // clinical ankle curve.
    const double shank = a.hip - kPelvisTilt - a.knee;  // shank pitch
    double pitch = shank + a.ankle;
    if (t < kFootFlat) {
      const double u = t / kFootFlat;
      pitch = strike_pitch_ * (1.0 + u * u * (2.0 * u - 3.0)) +
              strike_rate_ * kFootFlat * u * (1.0 - u) * (1.0 - u);
    } else {
      pitch *= smooth01((t - kHeelRise0) / (kHeelRise1 - kHeelRise0));
    }
    a.ankle = pitch - shank;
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
    // On the ground the toes stay level: exactly max(0, -foot_pitch), so a
    // foot pivoting on its toes keeps its toe joint in place. In the air the
    // same, rounded (softplus, ~1 deg at a level sole) so the toe angle has
    // no kink; the two agree to 1e-8 deg at toe-off (foot pitch ~-30 deg).
    double toe = std::max(0.0, -foot_pitch);
    if (t > kToeOff) {
      const double x = -foot_pitch / kToeSoftness;
      toe = kToeSoftness * (x > 20.0 ? x : std::log1p(std::exp(x)));
    }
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

  // One leg with angles `a`, the pelvis at the walk's phase tau.
  LegChain chain(Side side, double tau, const LegAngles& a) const {
    LegChain c;
    c.r = left_targets(a, leg_phase(side, tau));
    const int up = side == Side::kLeft ? kLeftUpLeg : kRightUpLeg;
    if (side == Side::kRight)
      c.r = {mirror(c.r.thigh), mirror(c.r.shank), mirror(c.r.foot),
             mirror(c.r.toe)};
    c.hip = pelvis(tau) * skeleton_.rest[up].translation;
    c.knee = c.hip + c.r.thigh * skeleton_.rest[up + 1].translation;
    c.ankle = c.knee + c.r.shank * skeleton_.rest[up + 2].translation;
    c.toe = c.ankle + c.r.foot * skeleton_.rest[up + 3].translation;
    return c;
  }

  // The leg with its prescribed angles.
  LegChain prescribed(Side side, double tau) const {
    return chain(side, tau, angles(leg_phase(side, tau)));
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

  // The leg as the anchor (its own phase in [0, 0.5]): prescribed, except
  // that from kPullStart on its toe joint (on the ground) is moved, relative
  // to the hips, along a cubic that starts with no offset and no rate and
  // ends with the landing correction (see plan_landing), solved with knee
  // and ankle.
  LegChain anchor(Side side, double tau) const {
    const double t = std::min(leg_phase(side, tau), kOppositeStrike);
    const LegAngles a = angles(t);
    const LegChain c = chain(side, tau, a);
    if (t < kPullStart) return c;
    const Landing& l = landing_[static_cast<int>(side)];
    const double u = (t - kPullStart) / (kOppositeStrike - kPullStart);
    const float h00 = static_cast<float>(u * u * (3.0 - 2.0 * u));
    const float h11 = static_cast<float>(u * u * (u - 1.0));
    const Vec2 d = l.offset * h00 + l.rate * h11;  // (y, z)
    return reach_toe(side, tau, a, c.toe + Vec3(0.0f, d.x, d.y));
  }

  // The leg with the knee and ankle (deg) changed from `a` so that its toe
  // joint is at `toe` (relative to the hips) in the sagittal plane (Y and
  // Z); the thigh keeps its prescribed angle. Damped least squares
  // (Levenberg-Marquardt, numerical Jacobian), the knee kept from
  // over-extending: a goal out of reach (extreme stride_scale) gives the
  // closest pose instead of a broken leg.
  LegChain reach_toe(Side side, double tau, const LegAngles& a,
                     const Vec3& toe) const {
    auto at = [&](double da, double dk) {
      LegAngles b = a;
      b.ankle += da;
      b.knee += dk;
      return chain(side, tau, b);
    };
    auto miss = [&](double da, double dk) {
      const Vec3 d = at(da, dk).toe - toe;
      return std::array<double, 2>{d.y, d.z};
    };
    auto norm2 = [](const std::array<double, 2>& e) {
      return e[0] * e[0] + e[1] * e[1];
    };
    const double knee_min = kMinKnee - a.knee;  // lowest dk
    double da = 0.0, dk = 0.0, mu = 1e-6;
    std::array<double, 2> e = miss(da, dk);
    for (int it = 0; it < 60 && norm2(e) > 1e-14; ++it) {
      const double h = 0.05;
      const auto ap = miss(da + h, dk), am = miss(da - h, dk);
      const auto kp = miss(da, dk + h), km = miss(da, dk - h);
      const double ja[2] = {(ap[0] - am[0]) / (2 * h),
                            (ap[1] - am[1]) / (2 * h)};
      const double jk[2] = {(kp[0] - km[0]) / (2 * h),
                            (kp[1] - km[1]) / (2 * h)};
      // (J^T J + lambda I) s = J^T e
      const double aa = ja[0] * ja[0] + ja[1] * ja[1];
      const double ak = ja[0] * jk[0] + ja[1] * jk[1];
      const double kk = jk[0] * jk[0] + jk[1] * jk[1];
      const double ga = ja[0] * e[0] + ja[1] * e[1];
      const double gk = jk[0] * e[0] + jk[1] * e[1];
      const double lambda = mu * (aa + kk);
      const double m00 = aa + lambda, m11 = kk + lambda;
      const double det = m00 * m11 - ak * ak;
      if (!(det > 0.0)) break;
      const double sa = (ga * m11 - gk * ak) / det;
      const double sk = (gk * m00 - ga * ak) / det;
      const double na = std::clamp(da - sa, -60.0, 60.0);
      const double nk = std::clamp(dk - sk, knee_min, 60.0);
      const auto ne = miss(na, nk);
      if (norm2(ne) < norm2(e)) {
        da = na, dk = nk, e = ne;
        mu = std::max(mu * 0.1, 1e-9);
      } else {
        mu *= 10.0;
        if (mu > 1e6) break;
      }
    }
    return at(da, dk);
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

  // Local transforms at phase tau with the legs `legs`; translations are the
  // rest offsets (the caller sets the hips' translation).
  void pose(double tau, const LegChain legs[kSideCount],
            std::vector<Transform>& local) const {
    local = skeleton_.rest;
    const Quat pelvis_w = pelvis(tau);
    local[kHips].rotation = pelvis_w;

    // Spine: the thorax counter-rotates against the pelvis and stays upright
    // and level; the head looks straight ahead.
    const Quat trunk_w = yaw_deg(-kTrunkCounter * pelvis_yaw(tau)) *
                         axis_angle(kTrunkLean, Vec3(1, 0, 0));
    const Quat spine_w = glm::slerp(pelvis_w, trunk_w, 0.5f);
    const Quat head_w(1, 0, 0, 0);
    const Quat neck_w = glm::slerp(trunk_w, head_w, 0.5f);
    local[kSpine].rotation = glm::normalize(glm::inverse(pelvis_w) * spine_w);
    local[kSpine1].rotation = glm::normalize(glm::inverse(spine_w) * trunk_w);
    local[kNeck].rotation = glm::normalize(glm::inverse(trunk_w) * neck_w);
    local[kHead].rotation = glm::normalize(glm::inverse(neck_w) * head_w);

    const auto [ls, le] = left_arm(wrap01(tau));
    const auto [rs, re] = left_arm(wrap01(tau + 0.5));
    local[kLeftArm].rotation = ls;
    local[kLeftForeArm].rotation = le;
    local[kRightArm].rotation = mirror(rs);
    local[kRightForeArm].rotation = mirror(re);

    for (int s = 0; s < kSideCount; ++s) {
      const int up = s == 0 ? kLeftUpLeg : kRightUpLeg;
      const LegTargets& r = legs[s].r;
      local[up].rotation = glm::normalize(glm::inverse(pelvis_w) * r.thigh);
      local[up + 1].rotation = glm::normalize(glm::inverse(r.thigh) * r.shank);
      local[up + 2].rotation = glm::normalize(glm::inverse(r.shank) * r.foot);
      local[up + 3].rotation = glm::normalize(glm::inverse(r.foot) * r.toe);
    }
  }

 private:
  // The correction of a leg's toe joint (relative to the hips; Y, Z) at the
  // opposite heel strike and its rate there (per unit of the blend from
  // kPullStart): it puts the leading heel on the ground, and makes the
  // body's velocity before the strike (from the anchor's toe) equal to the
  // one after it (from the leading heel), so the heel lands at rest.
  struct Landing {
    Vec2 offset{0.0f}, rate{0.0f};
  };

  void plan_landing(Side side) {
    const Side lead = other_side(side);
    // The walk's phase at which this leg reaches its own phase 0.5.
    const double strike = side == Side::kLeft ? kOppositeStrike : 0.0;
    const double e = 1e-5;  // phase step of the velocities
    const LegChain a0 = prescribed(side, strike - e);
    const LegChain a1 = prescribed(side, strike);
    const LegChain l0 = prescribed(lead, strike);
    const LegChain l1 = prescribed(lead, strike + e);
    const auto heel = lowest(lead, l0);
    const float own = lowest(side, a1).second;
    const Vec3 v_toe = (a1.toe - a0.toe) / static_cast<float>(e);
    const Vec3 v_heel =
        (sole_point(lead, l1, heel.first) - sole_point(lead, l0, heel.first)) /
        static_cast<float>(e);
    const float span = static_cast<float>(kOppositeStrike - kPullStart);
    Landing& l = landing_[static_cast<int>(side)];
    l.rate = span * Vec2(v_heel.y - v_toe.y, v_heel.z - v_toe.z);
    // Height: the leading heel's. Along: none, so the trailing foot stays
    // where the prescribed curves put it and lifts off without scraping.
    l.offset = Vec2(heel.second - own, 0.0f);
  }

  static Vec3 sole_point(const LegChain& c, const ContactPoint& p) {
    const bool on_toe = p.joint == kLeftToeBase || p.joint == kRightToeBase;
    return on_toe ? c.toe + c.r.toe * p.local : c.ankle + c.r.foot * p.local;
  }

  Skeleton skeleton_;
  float scale_;
  float stride_scale_;
  double strike_pitch_ = 0.0, strike_rate_ = 0.0;
  std::vector<ContactPoint> sole_[kSideCount];
  Landing landing_[kSideCount];
};

// ---------------------------------------------------------------------------
// Root motion from the planted feet
// ---------------------------------------------------------------------------

// Substeps per frame for integrating the root; even, so that half a cycle is
// a whole number of substeps and the two halves mirror each other (no lateral
// drift per cycle, up to rounding).
constexpr int kSubsteps = 8;

// The anchor at phase tau: the left leg over [0, 0.5), the right one after.
Side anchor_side(double tau) {
  return wrap01(tau) < kOppositeStrike ? Side::kLeft : Side::kRight;
}

class Walk {
 public:
  Walk(const WalkModel& model, int frames)
      : model_(model), substeps_(frames * kSubsteps) {
    solve_root();
    // Where each toe joint is planted when its leg starts to trail: the left
    // at 0.5, the right at 0 (it has anchored the end of the cycle before).
    const int half = substeps_ / 2;
    planted_[0] = hips_[half] + model_.anchor(Side::kLeft, 0.5).toe;
    planted_[1] = hips_[0] + model_.anchor(Side::kRight, 0.0).toe;
  }

  // Hips translation at frame i (of `frames`).
  Vec3 hips(int frame) const {
    return hips_[static_cast<size_t>(frame) * kSubsteps];
  }

  // Both legs at frame i: the anchor as it rolls, the trailing leg with its
  // toe joint held where it was planted, the swinging leg as prescribed.
  void legs(int frame, LegChain out[kSideCount]) const {
    const double tau = static_cast<double>(frame) / (substeps_ / kSubsteps);
    const Vec3 h = hips(frame);
    for (int s = 0; s < kSideCount; ++s) {
      const Side side = static_cast<Side>(s);
      const double t = leg_phase(side, tau);
      if (t < kOppositeStrike) {
        out[s] = model_.anchor(side, tau);
      } else if (t < kRelease) {
        const LegAngles a = model_.angles(t);
        const Vec3 planted = planted_[s] - h;  // relative to the hips
        Vec3 goal = planted;
        if (t > kToeOff) {
          // Lift-off: from the planted toe to the prescribed one, starting
          // and ending with no speed, raised by a bump so that the toe
          // leaves the ground before it moves along it (the prescribed toe
          // is up to ~1 cm ahead of or behind the planted one here);
          // never below the ground.
          const Vec3 free = model_.chain(side, tau, a).toe;
          const double u = (t - kToeOff) / (kRelease - kToeOff);
          const float b = static_cast<float>(smooth01(u));
          const float bump =
              static_cast<float>(16.0 * u * u * (1.0 - u) * (1.0 - u) *
                                 kLiftBump * model_.scale());
          goal = planted + b * (free - planted);
          goal.y = std::max(planted.y, goal.y + bump);
        }
        out[s] = model_.reach_toe(side, tau, a, goal);
      } else {
        out[s] = model_.prescribed(side, tau);
      }
    }
  }

 private:
  // Hips translation at every substep: horizontally, minus the motion
  // (relative to the hips) of the anchor foot's lowest sole point, so that
  // it rolls on the ground without slipping; vertically, that point on
  // y = 0 (or the swinging foot's, if lower).
  void solve_root() {
    hips_.resize(substeps_ + 1);
    Vec2 xz(0.0f);
    for (int m = 0; m < substeps_; ++m) {
      const double t0 = static_cast<double>(m) / substeps_;
      const double t1 = static_cast<double>(m + 1) / substeps_;
      const Side side = anchor_side(t0);
      const LegChain c0 = model_.anchor(side, t0);
      const LegChain c1 = model_.anchor(side, t1);
      const auto low = model_.lowest(side, c0);
      // A swinging foot that would dip below the anchor (only with extreme
      // stride_scale: the hip's range shrinks, the knee's does not) lifts
      // the body instead of going through the ground.
      float ground = low.second;
      const Side swing = other_side(side);
      if (leg_phase(swing, t0) >= kRelease)
        ground = std::min(
            ground, model_.lowest(swing, model_.prescribed(swing, t0)).second);
      hips_[m] = Vec3(xz.x, -ground, xz.y);
      const Vec3 d = model_.sole_point(side, c1, low.first) -
                     model_.sole_point(side, c0, low.first);
      xz -= Vec2(d.x, d.z);
    }
    hips_[substeps_] = Vec3(xz.x, hips_[0].y, xz.y);
  }

  const WalkModel& model_;
  int substeps_;
  std::vector<Vec3> hips_;
  Vec3 planted_[kSideCount];
};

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
  if (!(fps >= 1.0f && fps <= 1000.0f))
    return {
        StatusCode::kOutOfRange,
        "WalkerOptions.fps must be in [1, 1000], got " + std::to_string(fps)};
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

  const Walk walk(model, o.frames);
  Clip& clip = c.clip;
  clip.fps = o.fps;
  clip.frame_count = o.frames;
  clip.joint_count = kJointCount;
  clip.locals.reserve(static_cast<size_t>(o.frames) * kJointCount);
  std::vector<Transform> local;
  LegChain legs[kSideCount];
  for (int i = 0; i < o.frames; ++i) {
    walk.legs(i, legs);
    model.pose(static_cast<double>(i) / o.frames, legs, local);
    local[kHips].translation = walk.hips(i);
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
