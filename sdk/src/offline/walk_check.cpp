#include "gait/offline/walk_check.h"

#include <cmath>
#include <cstdio>

namespace gait {

Status check_walk(const CycleReport& r, const std::string& name, float source_fps) {
  const bool duration_ok = r.duration_s >= kMinWalkCycleSeconds && r.duration_s <= kMaxWalkCycleSeconds;
  const bool speed_ok = r.speed_mps >= kMinWalkSpeed && r.speed_mps <= kMaxWalkSpeed;
  if (duration_ok && speed_ok) return Status::Ok();
  char measured[160], limits[160], hint[200];
  std::snprintf(measured, sizeof measured, "one cycle (%d frames) lasts %.3g s and moves at %.3g m/s",
                r.frames, r.duration_s, r.speed_mps);
  std::snprintf(limits, sizeof limits, "a walk cycle lasts %g..%g s and moves at %g..%g m/s",
                kMinWalkCycleSeconds, kMaxWalkCycleSeconds, kMinWalkSpeed, kMaxWalkSpeed);
  if (!duration_ok)
    std::snprintf(hint, sizeof hint,
                  "check the clip's frame rate: it plays at %.3g frames per second (a BVH's "
                  "Frame Time is seconds per frame, e.g. 0.0083333 for 120 fps)",
                  source_fps);
  else
    std::snprintf(hint, sizeof hint,
                  "check the clip's units: its legs are %.3g m long (for a BVH, give --scale, "
                  "metres per file unit)",
                  r.leg_length_m);
  return {StatusCode::kUnsupported,
          name + ": not a walk: " + measured + "; " + limits + "; " + hint};
}

}  // namespace gait
