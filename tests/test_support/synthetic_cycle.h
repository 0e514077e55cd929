// A small synthetic cycle for tests and benchmarks that need a valid asset
// without importing anything: hips and two legs of upper/lower/foot/toe.
// Each test animates it its own way (the frozen asset file's content is
// built from float literals only, so its bits are the same everywhere).
#pragma once

#include <vector>

#include "gait/runtime/cycle.h"

namespace gait::test {

// A transform that only translates (m).
Transform translated(float x, float y, float z);

// The skeleton (hips at 0.9 m; +X is the character's left, it faces +Z, Y
// up), its leg map, `frames` frames at `fps`. The locals, the root
// trajectory and the phases are left for the caller to fill (each frame's
// pose can start from skeleton.rest).
Cycle two_leg_cycle(int frames, float fps = 30.0f);

// One foot's phases, each one circular run: Flying for `flying` frames
// from frame `offset`, then Landing for `landing`, Supporting for
// `supporting`, and Departing for the rest of the cycle.
std::vector<FootPhase> phase_runs(int frames, int offset, int flying, int landing,
                                  int supporting);

}  // namespace gait::test
