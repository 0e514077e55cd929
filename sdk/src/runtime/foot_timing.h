// Derived per-foot timing of a cycle (MotionAsset::prepare): the swing
// window, the passing frame and the stand of each foot (motion_asset.h,
// FootTimeline and FootStand).
#pragma once

#include <span>

#include "gait/runtime/motion_asset.h"

namespace gait {

// `model`: the cycle's root-space model poses, frame-major (N x joints).
// `timelines` must hold the phase starts already; the swing window and the
// passing frame are filled in, and `stands` entirely.
void derive_foot_timing(const Cycle& cycle, std::span<const Transform> model,
                        const LegGeometry legs[kSideCount], FootTimeline timelines[kSideCount],
                        FootStand stands[kSideCount]);

}  // namespace gait
