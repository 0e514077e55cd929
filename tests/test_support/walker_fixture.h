// The built-in walker as tests need it: analysed, and baked on a small box.
#pragma once

#include <memory>

#include "gait/offline/character.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/runtime/motion_asset.h"
#include "gait/runtime/param_index.h"

namespace gait::test {

// The legs found and the cycle analysed, for `character` (the built-in
// walker by default).
Result<CycleAnalysis> analysis_of(const Character& character);
Result<CycleAnalysis> walker_analysis();

// A small box for quick bakes: turn -1.5..1.5 rad (7), stride 0..1.5 (8),
// facing -0.6..0.6 rad (3), cadence 0.6..1.4 (3), no refinement: a few
// hundred samples, well under a second.
ParamBox small_box();

// `cycle` baked on small_box(); null on failure (the test then fails on it).
std::shared_ptr<const MotionAsset> small_bake(const Cycle& cycle);
// The built-in walker baked on small_box().
std::shared_ptr<const MotionAsset> small_walker_asset();
// Its index with the default options, built once per test program (the
// controllers of a test share it); null on failure.
const std::shared_ptr<const ParamIndex>& small_walker_index();
// The walker baked over the default box on a coarse 9 x 9 x 5 x 3 grid, no
// refinement (what the C tests' small bake desc asks for); null on failure.
std::shared_ptr<const MotionAsset> coarse_walker_asset();

}  // namespace gait::test
