// The public functions of figures.h: the colours the figures share with
// their readers, each figure (drawn in its own file, figure_drawing.h lists
// them), all of them at once, and their PNG files.
#include "gait/offline/figures.h"

#include <filesystem>

#include "canvas.h"
#include "figure_drawing.h"

namespace gait {

namespace {

FigureColor to_figure(raster::Rgb c) { return {c.r, c.g, c.b}; }

}  // namespace

FigureColor FigureImage::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) return {255, 255, 255};
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  if (i + 2 >= rgb.size()) return {255, 255, 255};
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

FigureColor figure_phase_color(FootPhase phase) {
  const int i = static_cast<int>(phase);
  return i >= 0 && i < kFootPhaseCount ? to_figure(figure::kPhaseColor[i]) : FigureColor{};
}
FigureColor figure_foot_color(Side side) {
  return to_figure(figure::kFootColor[static_cast<int>(side)]);
}
FigureColor figure_path_end_color() { return to_figure(figure::kPathEnd); }

Result<PhaseFigure> render_phase_figure(const Cycle& cycle, const std::string& label) {
  return figure::render_phases(cycle, label);
}

Result<DeformationFigure> render_deformation_figure(const Cycle& cycle, const std::string& label,
                                                    std::span<const DeformParams> panels) {
  return figure::render_deformations(cycle, label, panels);
}

Result<FootRepairFigure> render_foot_repair_figure(const Cycle& cycle, const std::string& label,
                                                   const DeformParams& params,
                                                   const QualitySettings& settings) {
  return figure::render_foot_repair(cycle, label, params, settings);
}

std::vector<const FigureImage*> Figures::images() const {
  std::vector<const FigureImage*> out = {&phases.image, &deformations.image};
  if (foot_repair) out.push_back(&foot_repair->image);
  return out;
}

Result<Figures> render_figures(const Cycle& cycle, const FigureOptions& options) {
  Figures f;
  Result<PhaseFigure> ph = render_phase_figure(cycle, options.label);
  if (!ph.ok()) return ph.status();
  f.phases = std::move(ph).value();
  Result<DeformationFigure> de = render_deformation_figure(cycle, options.label, options.panels);
  if (!de.ok()) return de.status();
  f.deformations = std::move(de).value();
  if (options.foot_repair) {
    Result<FootRepairFigure> fr = render_foot_repair_figure(
        cycle, options.label, options.foot_repair_params, options.settings);
    if (!fr.ok()) return fr.status();
    f.foot_repair = std::move(fr).value();
  }
  return f;
}

std::vector<std::string> figure_names(const FigureOptions& options) {
  std::vector<std::string> names = {"phases", "deformations"};
  if (options.foot_repair) names.push_back("foot_repair");
  return names;
}

Result<std::vector<uint8_t>> encode_figure_png(const FigureImage& image) {
  return raster::encode_png(image.width, image.height, image.rgb, "figures", image.name);
}

Status write_figure_png(const FigureImage& image, const std::string& path) {
  return raster::write_png(path, image.width, image.height, image.rgb, "figures", image.name);
}

Status write_figures(const Cycle& cycle, const FigureOptions& options,
                     const std::string& directory, std::vector<std::string>* written) {
  Result<Figures> figs = render_figures(cycle, options);
  if (!figs.ok()) return figs.status();
  GAIT_RETURN_IF_ERROR(raster::ensure_directory(directory, "figures"));
  for (const FigureImage* im : figs->images()) {
    const std::string path = (std::filesystem::path(directory) / (im->name + ".png")).string();
    GAIT_RETURN_IF_ERROR(write_figure_png(*im, path));
    if (written) written->push_back(path);
  }
  return Status::Ok();
}

}  // namespace gait
