// phases.png: per foot, the four foot phases over the cycle's frames as a
// coloured strip, under a plot of the ankle and toe heights (root space).
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "figure_drawing.h"
#include "gait/offline/figures.h"

namespace gait::figure {

using raster::Canvas;
using raster::kTextHeight;

namespace {

float stance_fraction(const Cycle& c, Side s) {
  int k = 0;
  for (int i = 0; i < c.frame_count; ++i) k += c.phase(s, i) != FootPhase::kFlying;
  return static_cast<float>(k) / c.frame_count;
}

float double_support_fraction(const Cycle& c) {
  int k = 0;
  for (int i = 0; i < c.frame_count; ++i)
    k += c.phase(Side::kLeft, i) != FootPhase::kFlying &&
         c.phase(Side::kRight, i) != FootPhase::kFlying;
  return static_cast<float>(k) / c.frame_count;
}

}  // namespace

Result<PhaseFigure> render_phases(const Cycle& cycle, const std::string& label) {
  Result<std::shared_ptr<const MotionAsset>> prepared = prepare(cycle, {});
  if (!prepared.ok()) return prepared.status();
  const MotionAsset& a = **prepared;
  const Cycle& c = a.cycle();
  const int n = c.frame_count;

  // Heights (cm, root space: the ground is y = 0) of the ankle and toe.
  std::vector<float> ankle[kSideCount], toe[kSideCount];
  float lo = 0.0f, hi = 1.0f;
  for (int s = 0; s < kSideCount; ++s) {
    const Side side = static_cast<Side>(s);
    const int foot = c.legs.leg(side).foot, tip = tip_joint(a, side);
    for (int i = 0; i < n; ++i) {
      ankle[s].push_back(100.0f * a.model(i)[foot].translation.y);
      if (tip != kNoJoint) toe[s].push_back(100.0f * a.model(i)[tip].translation.y);
    }
    for (float v : ankle[s]) lo = std::min(lo, v), hi = std::max(hi, v);
    for (float v : toe[s]) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  const bool has_toe = !toe[0].empty() && !toe[1].empty();
  const std::string tip_name = c.legs.leg(Side::kLeft).toe != kNoJoint ? "toe" : "foot tip";

  const FrameAxis ax = frame_axis(n);
  const std::string title = "Foot phases of " + cycle_title(c, label);
  const std::string subtitle =
      "stance: right " + fmt("%.0f", 100.0 * stance_fraction(c, Side::kRight)) + " %, left " +
      fmt("%.0f", 100.0 * stance_fraction(c, Side::kLeft)) + " %; double support " +
      fmt("%.0f", 100.0 * double_support_fraction(c)) + " %";
  std::vector<LegendItem> legend = phase_legend();
  legend.push_back({"ankle", kAnkle, 1});
  if (has_toe) legend.push_back({tip_name, kToe, 1});
  const std::string xtitle = "frame (frame i is at cycle fraction i/" + std::to_string(n) +
                             "; frame " + std::to_string(n) + " = frame 0 of the next cycle)";

  const int plot_h = 150, strip_h = 24;
  const int legend_y = kMargin + 2 * kLine;
  const int block_top = legend_y + kLine + 12;
  const int block_h = kLine + kLine + plot_h + 6 + strip_h + 7 + kTextHeight + 18;
  const int width = std::max({ax.left + ax.width + kMargin + 8,
                              kMargin * 2 + Canvas::text_width(title),
                              kMargin * 2 + legend_width(legend),
                              ax.left + Canvas::text_width(xtitle) + kMargin});
  const int height = block_top + kSideCount * block_h + kLine + kMargin;
  Canvas cv(width, height);
  draw_heading(&cv, title, subtitle);
  draw_legend(&cv, kMargin, legend_y, legend);

  PhaseFigure fig;
  int y = block_top;
  for (Side side : kFootOrder) {
    const int s = static_cast<int>(side);
    draw_foot_title(&cv, y, side);
    FramePlot plot = frame_plot(ax, y + 2 * kLine, plot_h);
    draw_frame_axes(&cv, &plot, lo, hi, "height above the ground (cm, root space)", c, side);
    if (has_toe) plot.draw_curve(&cv, toe[s], kToe, false);
    plot.draw_curve(&cv, ankle[s], kAnkle, false);

    fig.strips[s] = draw_phase_strip(&cv, c, side, ax, plot.top + plot_h + 6, strip_h);
    y += block_h;
  }
  cv.text(ax.left, y, xtitle, kText);
  fig.image = finish("phases", &cv);
  return fig;
}

}  // namespace gait::figure
