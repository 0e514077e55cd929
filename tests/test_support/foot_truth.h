// Walks a controller through a strafe, sharp turns, a stop and a start,
// and checks every tick that its FootState says what the posed foot does:
// the part by phase, a contact weight in [0, 1] (0 Flying, 1 Supporting),
// and a foot reported locked held by its whole foot or its toe at a point
// on the ground right under that part, which does not move in the world
// while the same part holds it.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "gait/runtime/controller.h"

namespace gait::test {

struct FootTruth {
  std::string violation;  // the first thing that was not so; empty when all held
  int supporting = 0;          // foot-ticks Supporting ...
  int supporting_locked = 0;   // ... and of them pinned
  int departing = 0;           // foot-ticks Departing ...
  int toe_locked = 0;          // ... and of them pinned by the toe
  float worst_drift_m = 0.0f;  // largest motion of a pinned part since its pin began
};

inline FootContact contact_part_of(FootPhase p) {
  switch (p) {
    case FootPhase::kFlying: return FootContact::kNone;
    case FootPhase::kLanding: return FootContact::kHeel;
    case FootPhase::kSupporting: return FootContact::kFoot;
    case FootPhase::kDeparting: return FootContact::kToe;
  }
  return FootContact::kNone;
}

// The commands at time t (s): straight, sideways facing ahead, sharp turns
// back and forth, a stop, and off again slowly at an angle.
inline void foot_truth_command(float t, Vec2* v, float* facing) {
  if (t < 3.0f) {
    *v = Vec2(0.0f, 1.2f);
    *facing = 0.0f;
  } else if (t < 6.0f) {
    *v = Vec2(0.9f, 0.0f);
    *facing = 0.0f;
  } else if (t < 9.0f) {
    const float a = (static_cast<int>(t * 1.5f) % 2 ? 1.0f : -1.0f) * 1.8f;
    *v = 1.1f * Vec2(std::sin(a), std::cos(a));
    *facing = a;
  } else if (t < 10.5f) {
    *v = Vec2(0.0f);
    *facing = 0.0f;
  } else {
    *v = 0.6f * Vec2(std::sin(2.4f), std::cos(2.4f));
    *facing = 1.0f;
  }
}

inline FootTruth check_foot_truth(Controller& c, float seconds = 14.0f, float dt = 1.0f / 60.0f) {
  FootTruth r;
  const MotionAsset& a = c.asset();
  Vec3 pinned_at[kSideCount];
  bool was_pinned[kSideCount] = {false, false};
  FootContact pinned_part[kSideCount] = {FootContact::kNone, FootContact::kNone};
  const int ticks = static_cast<int>(seconds / dt);
  for (int i = 0; i < ticks && r.violation.empty(); ++i) {
    Vec2 v;
    float facing;
    foot_truth_command(static_cast<float>(i) * dt, &v, &facing);
    if (!c.tick(dt, v, facing).ok()) {
      r.violation = "tick " + std::to_string(i) + " failed";
      break;
    }
    for (int s = 0; s < kSideCount && r.violation.empty(); ++s) {
      const Side side = static_cast<Side>(s);
      const FootState& f = c.foot(side);
      auto fail = [&](const std::string& what) {
        std::ostringstream m;
        m << "tick " << i << ", foot " << s << " (" << foot_phase_name(f.phase) << ", "
          << foot_contact_name(f.contact_part) << "): " << what;
        r.violation = m.str();
      };
      if (f.contact_part != contact_part_of(f.phase)) {
          fail("part does not match the phase");
          return r;
        }
      if (!(f.contact >= 0.0f && f.contact <= 1.0f)) {
          fail("contact outside [0, 1]");
          return r;
        }
      if (f.phase == FootPhase::kFlying && f.contact != 0.0f) {
          fail("contact in the air");
          return r;
        }
      if (f.phase == FootPhase::kSupporting) {
        if (f.contact != 1.0f) {
          fail("Supporting contact below 1");
          return r;
        }
        ++r.supporting;
        r.supporting_locked += f.locked ? 1 : 0;
      }
      if (f.phase == FootPhase::kDeparting) {
        ++r.departing;
        r.toe_locked += f.locked ? 1 : 0;
      }
      if (!f.locked) {
        was_pinned[s] = false;
        continue;
      }
      if (f.phase != FootPhase::kSupporting && f.phase != FootPhase::kDeparting)
        {
          fail("locked while not on the ground");
          return r;
        }
      if (f.lock_position.y != 0.0f) {
          fail("lock off the ground");
          return r;
        }
      const int tip = a.leg(side).tip != kNoJoint ? a.leg(side).tip : a.cycle().legs.leg(side).foot;
      const Vec3 part =
          f.contact_part == FootContact::kToe
              ? transform_point(c.root_transform(),
                                c.model_pose()[static_cast<size_t>(tip)].translation)
              : f.ankle_position;
      const float off = std::hypot(part.x - f.lock_position.x, part.z - f.lock_position.z);
      if (off > FootState::kPinTolerance)
        {
          fail("the pinned part is " + std::to_string(off * 1000.0f) + " mm off its lock");
          return r;
        }
      if (!was_pinned[s] || pinned_part[s] != f.contact_part) {
        pinned_at[s] = part;
        pinned_part[s] = f.contact_part;
        was_pinned[s] = true;
      }
      r.worst_drift_m = std::max(
          r.worst_drift_m, std::hypot(part.x - pinned_at[s].x, part.z - pinned_at[s].z));
    }
  }
  return r;
}

}  // namespace gait::test
