// The bake's human-facing outputs: coverage statistics
// of the quality space (valid fraction overall and per axis, the valid speed
// range at each turn rate and facing offset) and PNG heat maps of 2D slices
// through it — the paper's "danger areas".
//
// All functions read the samples of one bake: samples [0, box.grid_count())
// are the grid in ParamBox::grid_index order (cadence fastest); refinement
// samples, off the grid, follow them.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gait/core/status.h"
#include "gait/runtime/motion_asset.h"
#include "gait/runtime/quality.h"

namespace gait {

// Axis order of Coverage::per_axis.
enum class ParamAxisId : int { kTurn = 0, kStride = 1, kFacing = 2, kCadence = 3 };
inline constexpr int kParamAxisCount = 4;
const char* param_axis_name(ParamAxisId axis);  // "turn", "stride", "facing", "cadence"

// Valid fraction per grid value of one axis, over all grid values of the
// other three (grid samples only: refinement samples cluster at the valid
// boundary and would bias it).
struct AxisCoverage {
  std::string axis;                  // "turn", "stride", "facing" or "cadence"
  std::vector<float> values;         // the axis's grid values (rad or scale)
  std::vector<float> valid_fraction; // [0, 1], one per value
};

// The valid forward-speed range (Outcome::speed_along, m/s) at one turn rate
// or facing offset. `any` is false when no sample there is valid; min and max
// are then 0.
struct SpeedRange {
  float key = 0.0f;      // turn rate (rad/s) or facing offset (rad)
  float min_mps = 0.0f;
  float max_mps = 0.0f;
  bool any = false;
};

// One point of the coverage curve: the samples that qualify at
// `min_quality` (valid, quality >= it; ParamIndex's rule).
struct QualityCoverage {
  float min_quality = 0.0f;
  int samples = 0;             // qualifying samples, grid and refinement
  // Qualifying grid samples over grid samples (the share of the box's
  // volume); over all samples when the samples do not hold the whole grid.
  float valid_fraction = 0.0f;
  // The straight-walk speed range of the qualifying samples, as the
  // run-time envelope defines it (speed_range() at turn rate 0).
  SpeedRange speed;
};

// The thresholds of the coverage curve.
inline constexpr float kCoverageQualities[] = {0.5f, 0.7f, 0.8f, 0.9f, 0.95f};

struct Coverage {
  int samples = 0;             // all samples, grid and refinement
  int valid = 0;               // of `samples`
  float valid_fraction = 0;    // valid / samples (0 when there are none)
  // Counts by reason over all samples (index = DiscardReason; [0] = valid).
  int discarded[kDiscardReasonCount] = {};
  // The grid alone: box.grid_count() when the samples hold the whole grid,
  // else 0 — and then per_axis holds only the axis names, the speed tables
  // are empty and neutral_speed.any is false.
  int grid_samples = 0;
  float grid_valid_fraction = 0;  // the valid share of the box's volume
  AxisCoverage per_axis[kParamAxisCount];  // turn, stride, facing, cadence
  // One entry per turn grid value (same index as per_axis[kTurn].values):
  // samples with that turn and the neutral facing (the grid value nearest 0),
  // any stride and cadence, refinement samples included. key = the outcome
  // turn rate of that turn at the neutral stride and cadence (rad/s).
  std::vector<SpeedRange> speed_by_turn_rate;
  // One entry per facing grid value, at the neutral turn (nearest 0); key =
  // the outcome facing offset (rad).
  std::vector<SpeedRange> speed_by_facing;
  // The valid speed range of straight walking, as the run-time envelope
  // defines it (envelope.h: speed_range() at turn rate 0 of every valid
  // sample, ground speed, facing and turn rate within the box's
  // tolerances), grid or not. key = 0 (the turn rate).
  SpeedRange neutral_speed;
  // The coverage curve: at each of kCoverageQualities, what a ParamIndex of
  // that min_quality would hold.
  std::vector<QualityCoverage> by_quality;
  // Mean of each term (QualityTerm order) over the grid samples, and the
  // share of valid grid samples whose lowest term it is (ties to the first).
  float mean_term[kQualityTermCount] = {};
  float limiting_share[kQualityTermCount] = {};
};

// Never fails: counts what it is given (zero counts for no samples). A
// sample whose reason is out of range counts as discarded but in no bin.
// `cycle_seconds` and `neutral_speed` (m/s) are the source cycle's
// (MotionAsset::cycle()), for the envelope's tolerances.
Coverage compute_coverage(const ParamBox& box, std::span<const QualitySample> samples,
                          float cycle_seconds, float neutral_speed);
// The same for a baked asset.
Coverage compute_coverage(const MotionAsset& asset);

// A readable Markdown summary for docs: totals, discards by reason, the valid
// fraction per axis value, and the valid speed ranges (angles in degrees).
std::string coverage_table_markdown(const Coverage& c);

// Every field of Coverage, in SI units (rad, rad/s, m/s); discards keyed by
// reason name.
nlohmann::json coverage_json(const Coverage& c);

// Checks that the samples can be drawn: the box has at least one value per
// axis and finite bounds, there are at least box.grid_count() samples, and
// each grid sample's parameters are the grid values at its index.
Status check_quality_grid(const ParamBox& box, std::span<const QualitySample> samples);

// One rendered map: a 2D slice of the grid, the other two axes at their
// neutral grid values (nearest turn 0, stride 1, facing 0, cadence 1).
// Column i is value i of the x axis (left to right); row j is value j of the
// y axis, drawn bottom to top.
struct MapImage {
  std::string name;            // file stem, e.g. "turn_x_stride" (x axis first)
  int width = 0, height = 0;   // pixels
  std::vector<uint8_t> rgb;    // width * height * 3, row-major, top row first
  // Where the cells are, so tools and tests can read them back.
  int columns = 0, rows = 0;   // grid values of the x and y axes
  int cell_px = 0;             // side of one cell (pixels)
  int grid_left = 0, grid_top = 0;  // top-left pixel of the cell block
  int cell_center_x(int i) const { return grid_left + i * cell_px + cell_px / 2; }
  int cell_center_y(int j) const { return grid_top + (rows - 1 - j) * cell_px + cell_px / 2; }
};

// Slices turn x stride, stride x facing, turn x facing and stride x cadence.
// Valid cells are shaded by quality (light to dark green, 1 = darkest);
// discarded cells by reason (IK red, continuity magenta, collision blue).
// Then one map per graded term (QualityTerm order) of the turn x stride
// slice, every cell shaded by that term, discarded or not. Each map has a
// title, axis labels with ticks (degrees or scale), a legend with the
// gradient's scale (a tick every 0.1; 0, 0.5 and 1 labelled) and a
// black-and-white frame on the neutral cell. Returns an empty vector when
// check_quality_grid fails.
std::vector<MapImage> render_quality_maps(const ParamBox& box,
                                          std::span<const QualitySample> samples);

// The file stems of render_quality_maps(), in its order ("turn_x_stride",
// "stride_x_facing", "turn_x_facing", "stride_x_cadence", then
// "reach_turn_x_stride", "continuity_turn_x_stride",
// "clearance_turn_x_stride", "timing_turn_x_stride"): what a bake will
// write, known before it runs.
std::vector<std::string> quality_map_names();

// One map as PNG bytes. Errors: kInvalidArgument when its pixels do not
// match its size.
Result<std::vector<uint8_t>> encode_map_png(const MapImage& map);

// Renders the maps and writes each as <directory>/<name>.png, creating the
// directory if needed. `written` (optional) receives the paths written.
// Errors: InvalidArgument from check_quality_grid; IoError when the directory
// cannot be created or a file cannot be written.
Status write_quality_maps(const ParamBox& box, std::span<const QualitySample> samples,
                          const std::string& directory,
                          std::vector<std::string>* written = nullptr);

}  // namespace gait
