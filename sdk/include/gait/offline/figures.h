// Pictures of the concepts (docs/concepts.md), drawn from what the SDK
// itself computes, so a figure cannot drift from the code:
// - "phases": per foot, the four foot phases over the cycle's frames as a
//   coloured strip, under a plot of the ankle and toe heights (root space);
// - "deformations": top views of two chained cycles of the deformed root path
//   with the footprints (the lock positions: the deformed FK ankle and toe
//   where each Supporting phase starts), one panel per parameter vector;
// - "foot_repair": per foot, the ankle height of one deformed cycle as
//   animated (FK) and as repaired by the quality simulation, with the phases.
// `gait figures` writes them; scripts/make_docs.sh puts them into the docs.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gait/core/leg_map.h"
#include "gait/core/math.h"
#include "gait/core/status.h"
#include "gait/runtime/cycle.h"
#include "gait/runtime/deformation.h"
#include "gait/runtime/quality.h"

namespace gait {

struct FigureColor {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const FigureColor&) const = default;
};

// One rendered picture.
struct FigureImage {
  std::string name;          // file stem: "phases", "deformations", "foot_repair"
  int width = 0, height = 0; // pixels
  std::vector<uint8_t> rgb;  // width * height * 3, row-major, top row first
  // The colour at (x, y); white outside the image.
  FigureColor pixel(int x, int y) const;
};

// The colours the figures use, so tools and tests can read them back.
FigureColor figure_phase_color(FootPhase phase);  // the phase strips
FigureColor figure_foot_color(Side side);         // footprints and foot curves
FigureColor figure_path_end_color();              // the end of a deformed path

// Where one foot's phase strip is: frame i of the cycle fills the columns
// [left + i * frame_px, left + (i + 1) * frame_px), rows [top, top + height).
struct PhaseStripLayout {
  int left = 0, top = 0;
  int frame_px = 0;  // columns per frame
  int height = 0;    // rows
  int frames = 0;    // N
  int column_center_x(int frame) const { return left + frame * frame_px + frame_px / 2; }
  int center_y() const { return top + height / 2; }
};

struct PhaseFigure {
  FigureImage image;                    // "phases"
  PhaseStripLayout strips[kSideCount];  // indexed by Side
};

// Where a foot is planted: the deformed FK ankle and toe (or foot tip) at the
// first Supporting frame of a stance, projected on the ground (x, z; m).
struct Footprint {
  Side side = Side::kLeft;
  // Frame of the chained cycles (0 = the first frame shown) where Supporting
  // starts; negative for a foot already planted when the first cycle begins.
  int frame = 0;
  Vec2 ankle{0.0f};
  Vec2 toe{0.0f};
};

// One top view: +Z up the page and, as seen from above (right-handed, Y up),
// +X to the left. All panels of a figure share one scale and one extent.
struct DeformationPanel {
  DeformParams params;
  Outcome outcome;          // outcome_of(cycle, params)
  QualitySample sample;     // evaluate_quality() of params: valid, or why not
  std::vector<Vec2> path;   // projected root (x, z; m), 0 to 2N frames, 4 samples a frame
  std::vector<Footprint> footprints;  // in time order
  // The plot area (pixels) and its mapping from the ground plane.
  int plot_left = 0, plot_top = 0, plot_width = 0, plot_height = 0;
  float x_max = 0.0f, z_max = 0.0f;  // metres at the plot's left and top edges
  float px_per_m = 1.0f;
  Vec2 to_pixel(const Vec2& xz) const {
    return {plot_left + (x_max - xz.x) * px_per_m, plot_top + (z_max - xz.y) * px_per_m};
  }
};

struct DeformationFigure {
  FigureImage image;                     // "deformations"
  std::vector<DeformationPanel> panels;  // in the order asked for
};

struct FootRepairFigure {
  FigureImage image;  // "foot_repair"
  DeformParams params;
  QualitySample sample;                 // what evaluate_quality() said of params
  PhaseStripLayout strips[kSideCount];  // indexed by Side
};

// The four panels of docs/concepts.md: neutral; turn +90 deg per cycle;
// stride 0.6; facing offset +30 deg.
std::vector<DeformParams> default_deformation_panels();

// Errors (each function): InvalidArgument when cycle.validate() fails or the
// cycle's poses are unusable (MotionAsset::prepare's checks).
Result<PhaseFigure> render_phase_figure(const Cycle& cycle, const std::string& label);

// `panels` empty = default_deformation_panels(); at most 8. InvalidArgument
// also for a parameter vector that is not finite, has a negative stride or a
// cadence <= 0, or for more than 8 panels.
Result<DeformationFigure> render_deformation_figure(const Cycle& cycle, const std::string& label,
                                                    std::span<const DeformParams> panels = {});

// One deformed cycle (the first of the two evaluate_quality() simulates):
// per foot, the ankle height and ground speed as animated (FK, the deformed
// cycle on the deformed root) and as repaired, over the phase strip.
// Parameters checked as above; `settings` as for a bake (InvalidArgument when
// invalid, or when the simulation stops early because IK failed).
Result<FootRepairFigure> render_foot_repair_figure(const Cycle& cycle, const std::string& label,
                                                   const DeformParams& params,
                                                   const QualitySettings& settings = {});

struct FigureOptions {
  // Who the cycle is, for the titles, e.g. "builtin_walker (walk)".
  std::string label = "cycle";
  std::vector<DeformParams> panels;  // empty = default_deformation_panels()
  bool foot_repair = true;           // also draw foot_repair.png
  // The deformation of foot_repair.png: turn +60 deg per cycle (valid for
  // the built-in walker, and the FK feet slide on it).
  DeformParams foot_repair_params{kPi / 3.0f, 1.0f, 0.0f, 1.0f};
  QualitySettings settings;
};

struct Figures {
  PhaseFigure phases;
  DeformationFigure deformations;
  std::optional<FootRepairFigure> foot_repair;
  std::vector<const FigureImage*> images() const;  // in file order
};

Result<Figures> render_figures(const Cycle& cycle, const FigureOptions& options = {});

// The file stems render_figures() gives for these options, in file order
// ("phases", "deformations", and "foot_repair" unless options.foot_repair
// is false): what write_figures() will write, known before it runs.
std::vector<std::string> figure_names(const FigureOptions& options);

// One image as PNG bytes. kInvalidArgument when its pixels do not match its size.
Result<std::vector<uint8_t>> encode_figure_png(const FigureImage& image);

// Writes one image as a PNG. IoError when the file cannot be written.
Status write_figure_png(const FigureImage& image, const std::string& path);

// Renders the figures and writes each as <directory>/<name>.png, creating
// the directory if needed. `written` (optional) receives the paths written.
// Errors: those of render_figures; InvalidArgument for an empty directory;
// IoError when the directory cannot be created or a file cannot be written.
Status write_figures(const Cycle& cycle, const FigureOptions& options,
                     const std::string& directory, std::vector<std::string>* written = nullptr);

}  // namespace gait
