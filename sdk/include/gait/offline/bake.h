// Bake: sample the parameter box, judge every sample
// with evaluate_quality(), refine near the valid boundary, and return the
// immutable MotionAsset the run time uses.
#pragma once

#include <functional>
#include <memory>

#include "gait/core/status.h"
#include "gait/runtime/cycle.h"
#include "gait/runtime/motion_asset.h"

namespace gait {

// The most worker threads a bake takes: 4 x the hardware threads (more only
// add switching; tens of thousands exhaust the OS).
int max_bake_threads();

struct BakeOptions {
  ParamBox box;              // grid and refinement levels
  QualitySettings settings;  // thresholds (stored in the asset)
  int threads = 0;           // 0 = every hardware thread; at most max_bake_threads()
  // Also sample the box on the cycle played backward (reversed()), so that
  // a controller can walk backward (MotionAsset::backward()); twice the work.
  bool backward = true;
  // Called from the baking threads' coordinator (never concurrently) with
  // the samples done so far and the current total; optional.
  std::function<void(int done, int total)> progress;
};

struct BakeStats {
  int samples = 0;   // grid + refinement
  int grid_samples = 0;
  int refined_samples = 0;
  int valid = 0;
  // The backward walk's (BakeOptions::backward): the same grid, its own
  // refinement; its discards are not in `discarded`.
  int backward_samples = 0;
  int backward_refined_samples = 0;
  int backward_valid = 0;
  int discarded[kDiscardReasonCount] = {};  // index = DiscardReason (0 unused)
  double seconds = 0.0;
  int threads = 0;
};

struct BakeResult {
  std::shared_ptr<const MotionAsset> asset;
  BakeStats stats;
};

// Errors: those of MotionAsset::create() for the box and settings;
// kOutOfRange for a grid of over 20 million samples or threads outside
// 0..max_bake_threads(); kIoError when the OS refuses to start a worker
// thread (the message says which; the threads started are joined first).
// A bake in which no sample is valid is not an error here: BakeStats::valid
// is 0, and ParamIndex::build() refuses the asset.
Result<BakeResult> bake(const Cycle& cycle, const BakeOptions& options = {});

// A progress bar for a terminal: "[#####.....]  45%  20520/45600" on stderr,
// redrawn in place; prints nothing when stderr is not a terminal.
std::function<void(int, int)> terminal_progress_bar(const char* label);

}  // namespace gait
