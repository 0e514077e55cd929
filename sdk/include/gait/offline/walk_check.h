// What the cycle analysis accepts as a walk: a clip whose frame rate or
// units are wrong (a BVH Frame Time of 2 s, a skeleton in the wrong unit)
// gives a cycle no person walks, which the bake would then try to deform.
#pragma once

#include <string>

#include "gait/core/status.h"
#include "gait/offline/cycle_analysis.h"

namespace gait {

// One cycle (two steps) lasts this long (s): 24 to 480 steps per minute, far
// beyond the human 95..160 on both sides.
inline constexpr float kMinWalkCycleSeconds = 0.25f;
inline constexpr float kMaxWalkCycleSeconds = 5.0f;
// And moves this fast (m/s); a person walks at about 0.8..2.0.
inline constexpr float kMinWalkSpeed = 0.05f;
inline constexpr float kMaxWalkSpeed = 10.0f;

// kUnsupported "<name>: not a walk: one cycle lasts 266 s and moves at
// 0.005 m/s; ..." when the report is outside the limits above, saying what
// was measured and what to check; Ok otherwise. `source_fps` is the frame
// rate of the clip the cycle came from.
Status check_walk(const CycleReport& report, const std::string& name, float source_fps);

}  // namespace gait
