// foot_repair.png: per foot, the ankle height and ground speed of one
// deformed cycle as animated (FK) and as repaired, over the phase strip.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "figure_drawing.h"
#include "gait/offline/figures.h"

namespace gait::figure {

using raster::Canvas;
using raster::kTextHeight;

Result<FootRepairFigure> render_foot_repair(const Cycle& cycle, const std::string& label,
                                            const DeformParams& params,
                                            const QualitySettings& settings) {
  GAIT_RETURN_IF_ERROR(check_params(params));
  Result<std::shared_ptr<const MotionAsset>> prepared = prepare(cycle, settings);
  if (!prepared.ok()) return prepared.status();
  const MotionAsset& a = **prepared;
  const Cycle& c = a.cycle();
  const int n = c.frame_count;

  FootRepairFigure fig;
  fig.params = params;
  QualityTrace trace;
  fig.sample = evaluate_quality(a, params, &trace);
  if (static_cast<int>(trace.frames.size()) < n + 1)
    return Status{StatusCode::kInvalidArgument,
                  "figures: the foot repair simulation of " + panel_name(params) +
                      " stopped early (IK failed), nothing to draw"};

  // FK: the deformed animation placed on the deformed root, frames 0..N of
  // the first simulated cycle; repaired: the trace of the same frames.
  const std::vector<PathState> states = path_states(c, params);
  const float frame_s = 1.0f / (c.fps * params.cadence);
  std::vector<float> fk_h[kSideCount], rep_h[kSideCount], fk_v[kSideCount], rep_v[kSideCount];
  float h_lo = 0.0f, h_hi = 1.0f, v_hi = 0.1f;
  for (int s = 0; s < kSideCount; ++s) {
    const Side side = static_cast<Side>(s);
    const int foot = c.legs.leg(side).foot;
    std::vector<Vec3> fk(n + 1), rep(n + 1);
    for (int k = 0; k <= n; ++k) {
      const Transform root = root_transform(c, params, states[k + n], static_cast<float>(k % n));
      fk[k] = transform_point(root, a.model(k % n)[foot].translation);
      rep[k] = trace.frames[k].ankle[s];
    }
    for (int k = 0; k < n; ++k) {
      fk_h[s].push_back(100.0f * fk[k].y);
      rep_h[s].push_back(100.0f * rep[k].y);
      // Ground speed over the step to the next frame (m/s).
      fk_v[s].push_back(glm::length(ground(fk[k + 1]) - ground(fk[k])) / frame_s);
      rep_v[s].push_back(glm::length(ground(rep[k + 1]) - ground(rep[k])) / frame_s);
    }
    for (const auto* v : {&fk_h[s], &rep_h[s]})
      for (float x : *v) h_lo = std::min(h_lo, x), h_hi = std::max(h_hi, x);
    for (const auto* v : {&fk_v[s], &rep_v[s]})
      for (float x : *v) v_hi = std::max(v_hi, x);
  }

  constexpr float kSpeedAxisMax = 1.0f;  // m/s
  const FrameAxis ax = frame_axis(n);
  const std::string title = "Foot repair of " + cycle_title(c, label);
  const std::string subtitle =
      "one cycle deformed by " + panel_name(params) + ": IK error " +
      fmt("%.3f", fig.sample.ik_error) + " m, planted drift " +
      fmt("%.1f", 1000.0 * fig.sample.planted_drift) + " mm, " +
      (fig.sample.valid() ? "quality " + fmt("%.2f", fig.sample.quality)
                          : std::string("discarded: ") + discard_reason_text(fig.sample.reason));
  std::vector<LegendItem> legend = phase_legend();
  legend.push_back({"FK (deformed animation)", kFk, 2});
  legend.push_back({"repaired", kAnkle, 1});
  const std::string xtitle = "frame of the deformed cycle";

  const int plot_h = 110, strip_h = 20;
  const int legend_y = kMargin + 2 * kLine;
  const int block_top = legend_y + kLine + 12;
  const int block_h = kLine + 2 * (kLine + plot_h + 10) + strip_h + 7 + kTextHeight + 18;
  const int width = std::max({ax.left + ax.width + kMargin + 8,
                              kMargin * 2 + Canvas::text_width(title),
                              kMargin * 2 + Canvas::text_width(subtitle),
                              kMargin * 2 + legend_width(legend)});
  const int height = block_top + kSideCount * block_h + kLine + kMargin;
  Canvas cv(width, height);
  draw_heading(&cv, title, subtitle);
  draw_legend(&cv, kMargin, legend_y, legend);

  int y = block_top;
  for (Side side : kFootOrder) {
    const int s = static_cast<int>(side);
    draw_foot_title(&cv, y, side);
    FramePlot hp = frame_plot(ax, y + 2 * kLine, plot_h);
    draw_frame_axes(&cv, &hp, h_lo, h_hi, "ankle height (cm)", c, side);
    // FK on top: where the two agree its dashes still show.
    hp.draw_curve(&cv, rep_h[s], kAnkle, false);
    hp.draw_curve(&cv, fk_h[s], kFk, true);

    FramePlot vp = hp;
    vp.top = hp.top + plot_h + 10 + kLine;
    // The planted feet are the story: the swing (m/s) runs off the top.
    draw_frame_axes(&cv, &vp, 0.0f, std::min(v_hi, kSpeedAxisMax),
                    v_hi > kSpeedAxisMax ? "ankle ground speed (m/s; the swing runs off the top)"
                                         : "ankle ground speed (m/s)",
                    c, side);
    vp.draw_curve(&cv, rep_v[s], kAnkle, false);
    vp.draw_curve(&cv, fk_v[s], kFk, true);

    fig.strips[s] = draw_phase_strip(&cv, c, side, ax, vp.top + plot_h + 6, strip_h);
    y += block_h;
  }
  cv.text(ax.left, y, xtitle, kText);
  fig.image = finish("foot_repair", &cv);
  return fig;
}

}  // namespace gait::figure
