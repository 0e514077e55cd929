#include "gait/runtime/capsule.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace gait {
namespace {

// Squared length (m^2) below which a segment counts as a point (1 micron).
constexpr float kPointSegment2 = 1e-12f;
// sin^2 of the angle between the segments below which they count as
// parallel. Above it, a*e - b^2 is resolved well enough in floats for the
// general formula; below it that formula's s is noise, so the endpoints decide.
constexpr float kParallelSin2 = 1e-6f;

float clamp01(float v) { return std::min(1.0f, std::max(0.0f, v)); }

Status invalid(const std::string& what) {
  return {StatusCode::kInvalidArgument, "LegCollisionJob: " + what};
}

Status check_capsules(const char* side, std::span<const Capsule> capsules) {
  char buf[200];
  for (size_t i = 0; i < capsules.size(); ++i) {
    const Capsule& c = capsules[i];
    if (!is_finite(c.a) || !is_finite(c.b) || !std::isfinite(c.radius)) {
      std::snprintf(buf, sizeof(buf),
                    "%s[%zu] is not finite: a (%g, %g, %g), b (%g, %g, %g), "
                    "radius %g",
                    side, i, c.a.x, c.a.y, c.a.z, c.b.x, c.b.y, c.b.z,
                    c.radius);
      return invalid(buf);
    }
    if (c.radius < 0.0f) {
      std::snprintf(buf, sizeof(buf), "%s[%zu].radius is %g m; expected >= 0",
                    side, i, c.radius);
      return invalid(buf);
    }
  }
  return Status::Ok();
}

// True when every check of validate() passes, without building a Status.
// x - x is 0 for a finite x and NaN otherwise, so one sum tests them all.
bool passes_checks(const LegCollisionJob& j) {
  if (j.min_separation == nullptr || j.left.empty() || j.right.empty()) {
    return false;
  }
  float z = 0.0f;
  bool radii_ok = true;
  for (std::span<const Capsule> side : {j.left, j.right}) {
    for (const Capsule& c : side) {
      z += (c.a.x - c.a.x) + (c.a.y - c.a.y) + (c.a.z - c.a.z) +
           (c.b.x - c.b.x) + (c.b.y - c.b.y) + (c.b.z - c.b.z) +
           (c.radius - c.radius);
      radii_ok &= c.radius >= 0.0f;
    }
  }
  return z == 0.0f && radii_ok;
}

}  // namespace

SegmentClosestPoints closest_points_on_segments(const Vec3& p1, const Vec3& q1,
                                                const Vec3& p2,
                                                const Vec3& q2) {
  const Vec3 d1 = q1 - p1;
  const Vec3 d2 = q2 - p2;
  const Vec3 r = p1 - p2;
  const float a = glm::dot(d1, d1);
  const float e = glm::dot(d2, d2);
  const float f = glm::dot(d2, r);
  float s = 0.0f;
  float t = 0.0f;
  if (a <= kPointSegment2 && e <= kPointSegment2) {
    // Two points.
  } else if (a <= kPointSegment2) {
    t = clamp01(f / e);  // point p1 against segment 2
  } else {
    const float c = glm::dot(d1, r);
    if (e <= kPointSegment2) {
      s = clamp01(-c / a);  // point p2 against segment 1
    } else {
      const float b = glm::dot(d1, d2);
      const float denom = a * e - b * b;  // = a e sin^2(angle), >= 0
      if (denom > kParallelSin2 * a * e) {
        // Closest points of the infinite lines, clamped; if t leaves [0, 1]
        // clamp it and redo s for that end (the distance is convex in s, t).
        s = clamp01((b * f - c * e) / denom);
        t = (b * s + f) / e;
        if (t < 0.0f) {
          t = 0.0f;
          s = clamp01(-c / a);
        } else if (t > 1.0f) {
          t = 1.0f;
          s = clamp01((b - c) / a);
        }
      } else {
        // (Nearly) parallel: the minimum is at an endpoint of one segment.
        const auto dist2 = [&](float ss, float tt) {
          const Vec3 w = r + d1 * ss - d2 * tt;
          return glm::dot(w, w);
        };
        const float cand[4][2] = {{0.0f, clamp01(f / e)},
                                  {1.0f, clamp01((f + b) / e)},
                                  {clamp01(-c / a), 0.0f},
                                  {clamp01((b - c) / a), 1.0f}};
        float best = dist2(cand[0][0], cand[0][1]);
        s = cand[0][0];
        t = cand[0][1];
        for (int i = 1; i < 4; ++i) {
          const float d = dist2(cand[i][0], cand[i][1]);
          if (d < best) {
            best = d;
            s = cand[i][0];
            t = cand[i][1];
          }
        }
      }
    }
  }
  SegmentClosestPoints out;
  out.s = s;
  out.t = t;
  out.on_first = p1 + d1 * s;
  out.on_second = p2 + d2 * t;
  const Vec3 w = out.on_first - out.on_second;
  out.distance_squared = glm::dot(w, w);
  return out;
}

void leg_capsules(const Vec3& hip, const Vec3& knee, const Vec3& ankle, const Vec3& tip,
                  const float radii[3], Capsule out[3]) {
  out[0] = {hip, knee, radii[0]};
  out[1] = {knee, ankle, radii[1]};
  out[2] = {ankle, tip, radii[2]};
}

float capsule_separation(const Capsule& x, const Capsule& y) {
  const SegmentClosestPoints cp =
      closest_points_on_segments(x.a, x.b, y.a, y.b);
  return std::sqrt(cp.distance_squared) - x.radius - y.radius;
}

Status LegCollisionJob::validate() const {
  if (min_separation == nullptr) {
    return invalid("min_separation is null; it must point to a float");
  }
  if (left.empty()) return invalid("left has no capsules; expected at least 1");
  if (right.empty()) {
    return invalid("right has no capsules; expected at least 1");
  }
  GAIT_RETURN_IF_ERROR(check_capsules("left", left));
  GAIT_RETURN_IF_ERROR(check_capsules("right", right));
  return Status::Ok();
}

Status LegCollisionJob::run() const {
  // validate() only when the fast checks fail: it builds the message.
  if (!passes_checks(*this)) {
    Status st = validate();
    if (!st.ok()) return st;
  }
  float best = capsule_separation(left[0], right[0]);
  int best_left = 0;
  int best_right = 0;
  for (size_t i = 0; i < left.size(); ++i) {
    for (size_t j = (i == 0 ? 1 : 0); j < right.size(); ++j) {
      const float sep = capsule_separation(left[i], right[j]);
      if (sep < best) {
        best = sep;
        best_left = static_cast<int>(i);
        best_right = static_cast<int>(j);
      }
    }
  }
  *min_separation = best;
  if (left_index != nullptr) *left_index = best_left;
  if (right_index != nullptr) *right_index = best_right;
  return Status::Ok();
}

}  // namespace gait
