// Internal (not installed): the concept figures of figures.h and what they
// share — the palette, the layout constants, number formatting, the frame
// plots and phase strips drawn under them, the legend, and the root path of
// constant deformation parameters.
//
// One figure per file, each drawn by its render function here:
//   figure_phases.cpp        render_phases       phases.png
//   figure_deformations.cpp  render_deformations deformations.png
//   figure_foot_repair.cpp   render_foot_repair  foot_repair.png
// figures.cpp holds the public functions of figures.h: one per figure, the
// set of them, and the PNG files. A new figure is its result struct and
// public render function in gait/offline/figures.h, its own
// figure_<name>.cpp drawn with these helpers, its render function below, and
// its place in figures.cpp (the public function, render_figures(),
// Figures::images()).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "canvas.h"
#include "gait/offline/figures.h"
#include "gait/runtime/motion_asset.h"

namespace gait::figure {

inline constexpr float kRadToDeg = 180.0f / kPi;
inline constexpr int kMargin = 16;  // around the picture (pixels)
inline constexpr int kLine = raster::kTextHeight + 8;  // one line of text with its spacing (pixels)

// Phase strips: light swing, warm settling, strong planted, cool heel rise.
inline constexpr raster::Rgb kPhaseColor[kFootPhaseCount] = {
    {158, 202, 225},  // Flying
    {253, 174, 97},   // Landing
    {35, 139, 69},    // Supporting
    {128, 100, 162},  // Departing
};
inline constexpr raster::Rgb kFootColor[kSideCount] = {
    {31, 119, 180},  // left: blue
    {214, 39, 40},   // right: red
};
inline constexpr raster::Rgb kPathEnd{190, 0, 140};
inline constexpr raster::Rgb kBlack{0, 0, 0};
inline constexpr raster::Rgb kText{30, 30, 30};
inline constexpr raster::Rgb kAxis{120, 120, 120};
inline constexpr raster::Rgb kGrid{228, 228, 228};
inline constexpr raster::Rgb kGround{170, 170, 170};
inline constexpr raster::Rgb kPath{60, 60, 60};
inline constexpr raster::Rgb kFacing{110, 110, 110};
inline constexpr raster::Rgb kAnkle{30, 30, 120};
inline constexpr raster::Rgb kToe{200, 90, 0};
inline constexpr raster::Rgb kFk{150, 150, 150};

// The feet in the order the figures show them: right (the cycle starts with
// it Flying), then left.
inline constexpr Side kFootOrder[kSideCount] = {Side::kRight, Side::kLeft};

// printf of one number, without the sign of a negative zero ("-0.0" -> "0.0").
std::string fmt(const char* format, double v);
// "+90" / "-30" / "0" degrees.
std::string signed_degrees(float rad);
// A tick label with as many decimals as a tick `step` needs.
std::string tick_text(float v, float step);

// The cycle as the runtime sees it: MotionAsset::prepare() checks it and
// derives the root-space model poses, the phase timelines and the leg
// geometry that the figures draw. Errors start with "figures: ".
Result<std::shared_ptr<const MotionAsset>> prepare(const Cycle& cycle,
                                                   const QualitySettings& settings);
// InvalidArgument unless p is finite with stride >= 0 and cadence > 0.
Status check_params(const DeformParams& p);

// A plot over the cycle's frames: frame i sits at the centre of column i of
// the phase strip below it; y in data units, up.
struct FramePlot {
  int left = 0, top = 0, width = 0, height = 0;
  int frame_px = 1;
  float y_min = 0.0f, y_max = 1.0f, y_step = 1.0f;

  float x_of(float frame) const { return left + (frame + 0.5f) * frame_px; }
  float y_of(float v) const {
    return top + height - (v - y_min) / (y_max - y_min) * static_cast<float>(height);
  }
  // Extends [lo, hi] to whole ticks (at most ~6 of them).
  void set_range(float lo, float hi);
  void draw_axes(raster::Canvas* cv, const std::string& unit_title) const;
  // A curve through (i, v[i]) for frames 0..N-1, with a dot at each frame.
  // Clipped to the plot: what runs past y_max leaves through the top.
  void draw_curve(raster::Canvas* cv, const std::vector<float>& v, raster::Rgb c,
                  bool dashed) const;
};

// Layout of the frame axis shared by the phase and foot repair figures.
struct FrameAxis {
  int left = 0;      // x of frame 0's column
  int frame_px = 1;
  int width = 0;     // N * frame_px
};
FrameAxis frame_axis(int n);

// Phase boundaries of one foot as dotted verticals through a plot.
void draw_phase_boundaries(raster::Canvas* cv, const FramePlot& plot, const Cycle& c, Side s);

// The coloured strip of one foot's phases over the frame axis, `height` rows
// from `top`, and the frame ticks under it. Returns where it is.
PhaseStripLayout draw_phase_strip(raster::Canvas* cv, const Cycle& c, Side s, const FrameAxis& ax,
                                  int top, int height);

// Swatches and line keys in one row from (x, y). Returns the row's right edge.
struct LegendItem {
  std::string label;
  raster::Rgb color;
  int kind;  // 0 swatch, 1 line with dots, 2 dashed line, 3 disc, 4 ring, 5 footprint, 6 line, 7 dot
};
int draw_legend(raster::Canvas* cv, int x, int y, const std::vector<LegendItem>& items);
int legend_width(const std::vector<LegendItem>& items);

// "<label>: N frames at F fps = D s".
std::string cycle_title(const Cycle& c, const std::string& label);

// The picture named `name` (its file stem), taking the canvas's pixels.
FigureImage finish(std::string name, raster::Canvas* cv);

// The joint whose height stands for the toe: the toe, else the foot's tip.
inline int tip_joint(const MotionAsset& a, Side s) { return a.leg(s).tip; }

inline Vec2 ground(const Vec3& v) { return {v.x, v.z}; }

// Path states at the whole frames -N..2N of constant p, as the runtime
// integrates them (advance_path), then moved so that frame 0 is at the
// origin heading +Z. One cycle before frame 0 is kept for the feet that are
// already planted when the first cycle starts. advance_path turns each step
// by the current heading, so moving every state rigidly is the same as
// starting the integration at frame 0.
std::vector<PathState> path_states(const Cycle& c, const DeformParams& p);

// What p changes, e.g. "turn +90 deg/cycle, stride 0.6"; "neutral" for none.
std::string panel_name(const DeformParams& p);

// Why a sample was discarded, or "valid".
const char* discard_reason_text(DiscardReason r);

// ---- layout of a figure -----------------------------------------------------

// The title (black) and the subtitle under it, at the top left.
void draw_heading(raster::Canvas* cv, const std::string& title, const std::string& subtitle);
// "Right foot" / "Left foot" at (kMargin, y).
void draw_foot_title(raster::Canvas* cv, int y, Side side);
// The swatches of the four phases, for a legend.
std::vector<LegendItem> phase_legend();
// A plot over the frame axis, `height` rows from `top` (range not yet set).
FramePlot frame_plot(const FrameAxis& ax, int top, int height);
// Sets the plot's range to [lo, hi] in whole ticks and draws its axes with
// `unit_title` and the phase boundaries of foot s.
void draw_frame_axes(raster::Canvas* cv, FramePlot* plot, float lo, float hi,
                     const std::string& unit_title, const Cycle& c, Side s);

// ---- the figures (their public functions are in figures.h) ----------------

Result<PhaseFigure> render_phases(const Cycle& cycle, const std::string& label);
Result<DeformationFigure> render_deformations(const Cycle& cycle, const std::string& label,
                                              std::span<const DeformParams> panels);
Result<FootRepairFigure> render_foot_repair(const Cycle& cycle, const std::string& label,
                                            const DeformParams& params,
                                            const QualitySettings& settings);

}  // namespace gait::figure
