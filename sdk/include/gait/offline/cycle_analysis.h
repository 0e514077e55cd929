// Cycle analysis (docs/concepts.md, "The cycle"): from an imported clip to one
// self-concatenating, loop-closed Cycle with the four foot phases per foot.
#pragma once

#include <string>
#include <vector>

#include "gait/core/leg_map.h"
#include "gait/core/status.h"
#include "gait/offline/character.h"
#include "gait/runtime/cycle.h"

namespace gait {

struct CycleAnalysisOptions {
  // The cycle is resampled to about this rate (the frame count is rounded,
  // so the exact rate is frame_count / duration).
  float target_fps = 30.0f;
  // Contact: the lower of the ankle and toe within this height above its
  // stance level, as a fraction of the leg length (0.05 * 0.9 m = 4.5 cm).
  float contact_height = 0.05f;
  // Contact: horizontal speed below this fraction of the fastest foot speed.
  float contact_speed = 0.35f;
  // Source frames to search, inclusive; -1 = the whole clip. In a longer
  // take the cycle comes from its steady walking part (see CycleCandidate).
  int first_frame = -1;
  int last_frame = -1;
};

// One phase interval of one foot, in cycle fractions [start, end).
struct PhaseInterval {
  FootPhase phase;
  float start;
  float end;
};

struct FootReport {
  float stance_fraction = 0.0f;  // Landing + Supporting + Departing
  std::vector<PhaseInterval> phases;  // in time order from frame 0
};

// One window of a take the cycle could come from: the start frames whose
// seam matches best within a quarter period either side, each with its best
// period.
struct CycleCandidate {
  int source_first = 0;  // source frames [first, last]; last is identified with first
  int source_last = 0;
  float speed_mps = 0.0f;   // the hips' travel over the window / its duration
  float seam_error = 0.0f;  // largest joint mismatch (m) between its first and last frame
  float seam_score = 0.0f;  // what the choice minimizes: the seam plus the next frame's (m)
  // |speed of the second half - speed of the first| / speed (one step each).
  float speed_change = 0.0f;
  float double_support_fraction = 0.0f;  // frames with both feet down (source contacts)
  // speed >= half the take's peak walking speed and speed_change <= 0.2
  bool steady = false;
  bool walking = false;  // each foot down and up, a double support, each foot alone in turn
  bool chosen = false;
  std::string rejected;  // why not, for a steady/walking failure; empty otherwise
};

struct CycleReport {
  int frames = 0;
  float fps = 0.0f;
  float duration_s = 0.0f;
  float stride_length_m = 0.0f;  // root displacement over one cycle
  float speed_mps = 0.0f;
  // Largest joint position mismatch (m) at the seam between the last frame
  // and the first, in the root frame, before the residual was spread.
  float seam_error = 0.0f;
  int source_first = 0;  // first source frame of the cycle
  int source_last = 0;   // source frame identified with the first (the seam)
  bool root_motion_derived = false;  // the clip walked in place
  float double_support_fraction = 0.0f;
  float leg_length_m = 0.0f;
  FootReport feet[kSideCount];  // indexed by Side
  // How the window was chosen in a take longer than one cycle: the fastest
  // one-period window's speed, the rule that chose, and every candidate
  // (empty when the whole clip is the cycle).
  float peak_speed_mps = 0.0f;
  std::string selection;
  std::vector<CycleCandidate> candidates;
};

struct CycleAnalysis {
  Cycle cycle;
  CycleReport report;
};

Result<CycleAnalysis> analyze_cycle(const Character& character,
                                    const LegMap& legs,
                                    const CycleAnalysisOptions& options = {});

// Readable table: the numbers, then a phase timeline per foot
// (F Flying, L Landing, S Supporting, D Departing), one letter per frame.
std::string format_cycle_report(const CycleAnalysis& analysis);
// The report as one JSON object (fields as `gait analyze --json`).
std::string cycle_report_json(const CycleReport& report, int indent = 2);

// Phases of a finished cycle, recomputed (used on imports of exports).
CycleReport summarize_cycle(const Cycle& cycle);

}  // namespace gait
