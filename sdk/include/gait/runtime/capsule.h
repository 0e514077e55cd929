// Capsules for leg collision: closest points of two segments, the separation
// of two capsules, and a job that tests the left leg's capsules against the
// right leg's. Allocation-free, no virtual calls, no trigonometry.
#pragma once

#include <span>

#include "gait/core/math.h"
#include "gait/core/status.h"

namespace gait {

// A segment a-b swept by a sphere of `radius` (m). a == b is a sphere.
struct Capsule {
  Vec3 a{0.0f};
  Vec3 b{0.0f};
  float radius = 0.0f;
};

// Closest points of segment p1-q1 and segment p2-q2.
struct SegmentClosestPoints {
  float s = 0.0f;  // on_first = p1 + s * (q1 - p1), s in [0, 1]
  float t = 0.0f;  // on_second = p2 + t * (q2 - p2), t in [0, 1]
  Vec3 on_first{0.0f};
  Vec3 on_second{0.0f};
  float distance_squared = 0.0f;  // |on_first - on_second|^2 (m^2)
};

// Ericson, Real-Time Collision Detection, 5.1.9, made robust for the cases
// that break it in floats:
//  - a segment shorter than 1e-6 m is treated as the point at its start;
//  - nearly parallel segments (the sine of the angle between them below
//    ~1e-3) take the best of the four endpoint-to-segment distances, which is
//    where the minimum lies when the segments are parallel (for overlapping
//    parallel segments any point of the overlap is closest; one is returned).
// Inputs must be finite; NaN propagates to the result.
SegmentClosestPoints closest_points_on_segments(const Vec3& p1, const Vec3& q1,
                                                const Vec3& p2, const Vec3& q2);

// Distance between the two axes minus both radii (m): > 0 apart, 0 touching,
// < 0 penetrating by that depth. Inputs must be finite (NaN propagates);
// LegCollisionJob checks them.
float capsule_separation(const Capsule& x, const Capsule& y);

// The three capsules of one leg: thigh (hip to knee), shin (knee to ankle)
// and foot (ankle to its tip), with radii {thigh, shin, foot} (m). The one
// place the legs' capsules are made, for the bake's collision test, the
// run-time clearance and the reports.
void leg_capsules(const Vec3& hip, const Vec3& knee, const Vec3& ankle, const Vec3& tip,
                  const float radii[3], Capsule out[3]);

// Every capsule of the left leg against every capsule of the right leg (e.g.
// thigh, shin and foot of each; capsules of the same leg are not tested
// against each other). Reports the smallest separation and which pair.
struct LegCollisionJob {
  // ---- Inputs -------------------------------------------------------------
  std::span<const Capsule> left;   // at least one
  std::span<const Capsule> right;  // at least one
  // ---- Outputs (caller-owned) ---------------------------------------------
  float* min_separation = nullptr;  // required: smallest capsule_separation (m)
  int* left_index = nullptr;        // optional: index into `left` of that pair
  int* right_index = nullptr;       // optional: index into `right`
  // On ties the pair with the lowest left index, then right index, wins.

  // Failure cases, all checked before anything is written:
  //  - kInvalidArgument: min_separation is null; `left` or `right` is empty;
  //    a capsule's endpoint or radius is not finite; a radius is negative.
  Status validate() const;
  // validate(), then test all pairs. No allocation on success.
  Status run() const;
};

}  // namespace gait
