// deformations.png: top views of two chained cycles of the deformed root
// path with the footprints (the lock positions of foot repair), one panel
// per parameter vector, all on one scale.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "figure_drawing.h"
#include "gait/offline/figures.h"

namespace gait {

std::vector<DeformParams> default_deformation_panels() {
  return {
      {0.0f, 1.0f, 0.0f, 1.0f},
      {kPi / 2.0f, 1.0f, 0.0f, 1.0f},
      {0.0f, 0.6f, 0.0f, 1.0f},
      {0.0f, 1.0f, kPi / 6.0f, 1.0f},
  };
}

}  // namespace gait

namespace gait::figure {

using raster::Canvas;
using raster::kTextHeight;
using raster::Rgb;

namespace {

constexpr int kMaxPanels = 8;

// What a panel draws besides its DeformationPanel: the whole-frame path
// states and the body's facing every half cycle.
struct PanelWorld {
  std::vector<PathState> states;  // frames -N..2N (index k + N)
  std::vector<Vec2> facing_points;
  std::vector<Vec2> facing_dirs;
};

// An arrow from `from` to `to` (pixels) with a head of at most 8 pixels.
void draw_arrow(Canvas* cv, Vec2 from, Vec2 to, float thickness, Rgb c) {
  cv->line(from.x, from.y, to.x, to.y, thickness, c);
  const Vec2 d = to - from;
  const float len = glm::length(d);
  if (!(len > 1e-3f)) return;
  const Vec2 u = d / len, nrm(-u.y, u.x);
  const float head = std::min(8.0f, 0.45f * len);
  const Vec2 b = to - u * head;
  cv->line(to.x, to.y, b.x + nrm.x * head * 0.55f, b.y + nrm.y * head * 0.55f, thickness, c);
  cv->line(to.x, to.y, b.x - nrm.x * head * 0.55f, b.y - nrm.y * head * 0.55f, thickness, c);
}

}  // namespace

Result<DeformationFigure> render_deformations(const Cycle& cycle, const std::string& label,
                                              std::span<const DeformParams> panels_in) {
  std::vector<DeformParams> params(panels_in.begin(), panels_in.end());
  if (params.empty()) params = default_deformation_panels();
  if (static_cast<int>(params.size()) > kMaxPanels)
    return Status{StatusCode::kInvalidArgument,
                  "figures: at most " + std::to_string(kMaxPanels) + " deformation panels, got " +
                      std::to_string(params.size())};
  for (const DeformParams& p : params) GAIT_RETURN_IF_ERROR(check_params(p));
  Result<std::shared_ptr<const MotionAsset>> prepared = prepare(cycle, {});
  if (!prepared.ok()) return prepared.status();
  const MotionAsset& a = **prepared;
  const Cycle& c = a.cycle();
  const int n = c.frame_count;

  DeformationFigure fig;
  std::vector<PanelWorld> worlds;
  Vec2 lo(1e9f), hi(-1e9f);
  auto grow = [&](Vec2 v) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  };
  for (const DeformParams& p : params) {
    DeformationPanel panel;
    panel.params = p;
    panel.outcome = outcome_of(c, p);
    panel.sample = evaluate_quality(a, p);
    PanelWorld w;
    w.states = path_states(c, p);
    auto state_at = [&](int k) -> const PathState& { return w.states[k + n]; };
    // The root path, 4 samples a frame, from the whole-frame states.
    for (int k = 0; k < 2 * n; ++k)
      for (int j = 0; j < 4; ++j) {
        PathState s = state_at(k);
        if (j > 0) advance_path(c, p, static_cast<float>(k), k + 0.25f * j, &s);
        panel.path.push_back(s.position);
      }
    panel.path.push_back(state_at(2 * n).position);
    // Footprints: the deformed FK ankle and toe at each first Supporting
    // frame (the lock positions of foot repair), including the stance under
    // way at frame 0.
    for (Side side : kFootOrder) {
      auto support_starts_at = [&](int k) {
        const int f = ((k % n) + n) % n;
        return c.phase(side, f) == FootPhase::kSupporting &&
               c.phase(side, (f + n - 1) % n) != FootPhase::kSupporting;
      };
      // A foot on the ground at frame 0 (Supporting or Departing) stands
      // where its latest Supporting start before frame 0 put it.
      const FootPhase first = c.phase(side, 0);
      int k0 = 0;
      if (first == FootPhase::kSupporting || first == FootPhase::kDeparting)
        for (int k = 0; k >= -n; --k)
          if (support_starts_at(k)) {
            k0 = k;
            break;
          }
      for (int k = k0; k < 2 * n; ++k) {
        if (!support_starts_at(k)) continue;
        const int f = ((k % n) + n) % n;
        const Transform root = root_transform(c, p, state_at(k), static_cast<float>(f));
        const auto model = a.model(f);
        const int tip = tip_joint(a, side);
        Footprint fp;
        fp.side = side;
        fp.frame = k;
        fp.ankle = ground(transform_point(root, model[c.legs.leg(side).foot].translation));
        fp.toe = tip != kNoJoint ? ground(transform_point(root, model[tip].translation)) : fp.ankle;
        panel.footprints.push_back(fp);
      }
    }
    std::sort(panel.footprints.begin(), panel.footprints.end(),
              [](const Footprint& x, const Footprint& y) { return x.frame < y.frame; });
    // The body's facing every half cycle.
    for (int k = 0; k <= 2 * n; k += std::max(1, n / 2)) {
      const Transform root = root_transform(c, p, state_at(k), static_cast<float>(k % n));
      const Vec3 fwd = root.rotation * Vec3(0.0f, 0.0f, 1.0f);
      w.facing_points.push_back(state_at(k).position);
      w.facing_dirs.push_back(glm::normalize(Vec2(fwd.x, fwd.z)));
    }
    for (const Vec2& v : panel.path) grow(v);
    for (const Footprint& fp : panel.footprints) {
      grow(fp.ankle);
      grow(fp.toe);
    }
    fig.panels.push_back(std::move(panel));
    worlds.push_back(std::move(w));
  }

  // One extent and scale for all panels, on whole 0.5 m ticks.
  constexpr float kTick = 0.5f;
  lo = glm::floor((lo - Vec2(0.25f)) / kTick) * kTick;
  hi = glm::ceil((hi + Vec2(0.25f)) / kTick) * kTick;
  const Vec2 ext = hi - lo;
  const float px_per_m = std::clamp(std::min(330.0f / ext.x, 440.0f / ext.y), 20.0f, 400.0f);
  const int plot_w = static_cast<int>(std::lround(ext.x * px_per_m));
  const int plot_h = static_cast<int>(std::lround(ext.y * px_per_m));

  const std::string title = "Deformations of " + label + ": two chained cycles seen from above";
  const std::string subtitle =
      "p = (turn per cycle, stride, facing offset, cadence); speeds and turn rate from outcome_of()";
  std::vector<LegendItem> legend = {
      {"root path", kPath, 6},           {"start", kBlack, 4},
      {"second cycle starts", kPath, 7}, {"end", kPathEnd, 3},
      {"body facing", kFacing, 2},       {"left foot planted", kFootColor[0], 5},
      {"right foot planted", kFootColor[1], 5}};
  const std::string note1 =
      "Footprints: the deformed FK ankle (dot) and toe where each Supporting phase starts,";
  const std::string note2 = "i.e. the lock positions of foot repair. Grid: 0.5 m.";
  const std::string xtitle = "x (m), +X to the left";
  const std::string ztitle = "z (m)";

  const int cols = params.size() > 1 ? 2 : 1;
  const int rows = (static_cast<int>(params.size()) + cols - 1) / cols;
  const int label_lines = 5;
  const int label_gap = 12;  // between the labels and the plot's top tick
  const int ylabel_w = Canvas::text_width("-0.5") + 12;
  int cell_w = ylabel_w + plot_w + 36;
  for (const DeformationPanel& p : fig.panels)
    cell_w = std::max(cell_w, ylabel_w + Canvas::text_width(panel_name(p.params)) + 36);
  const int cell_h = label_lines * kLine + label_gap + plot_h + 2 * kLine + 20;
  const int legend_y = kMargin + 2 * kLine;
  const int legend_w = legend_width(legend);
  const bool legend_two_rows = kMargin * 2 + legend_w > cols * cell_w;
  const int grid_top = legend_y + (legend_two_rows ? 2 : 1) * kLine + 16;
  const int width = std::max({kMargin * 2 + cols * cell_w, kMargin * 2 + Canvas::text_width(title),
                              kMargin * 2 + Canvas::text_width(subtitle),
                              kMargin * 2 + Canvas::text_width(note1),
                              kMargin * 2 + (legend_two_rows ? legend_w / 2 + 120 : legend_w)});
  const int height = grid_top + rows * cell_h + 2 * kLine + kMargin;
  Canvas cv(width, height);
  draw_heading(&cv, title, subtitle);
  if (legend_two_rows) {
    const std::vector<LegendItem> first(legend.begin(), legend.begin() + 4);
    const std::vector<LegendItem> second(legend.begin() + 4, legend.end());
    draw_legend(&cv, kMargin, legend_y, first);
    draw_legend(&cv, kMargin, legend_y + kLine, second);
  } else {
    draw_legend(&cv, kMargin, legend_y, legend);
  }

  for (size_t i = 0; i < fig.panels.size(); ++i) {
    DeformationPanel& panel = fig.panels[i];
    const PanelWorld& w = worlds[i];
    const int cell_x = kMargin + static_cast<int>(i % cols) * cell_w;
    const int cell_y = grid_top + static_cast<int>(i / cols) * cell_h;
    panel.plot_left = cell_x + ylabel_w;
    panel.plot_top = cell_y + label_lines * kLine + label_gap;
    panel.plot_width = plot_w;
    panel.plot_height = plot_h;
    panel.x_max = hi.x;
    panel.z_max = hi.y;
    panel.px_per_m = px_per_m;
    const DeformParams& p = panel.params;
    const Outcome& o = panel.outcome;
    cv.text(cell_x, cell_y, std::string(1, static_cast<char>('a' + i)) + ") " +
                                panel_name(p), kBlack);
    cv.text(cell_x, cell_y + kLine,
            "p = (" + signed_degrees(p.turn) + " deg, " + fmt("%.2g", p.stride) + ", " +
                signed_degrees(p.facing) + " deg, " + fmt("%.2g", p.cadence) + ")",
            kText);
    cv.text(cell_x, cell_y + 2 * kLine,
            "speed along " + fmt("%.2f", o.speed_along) + ", across " +
                fmt("%.2f", o.speed_across) + " m/s",
            kText);
    cv.text(cell_x, cell_y + 3 * kLine,
            "turn rate " + fmt("%.1f", o.turn_rate * kRadToDeg) + " deg/s", kText);
    const QualitySample& q = panel.sample;
    cv.text(cell_x, cell_y + 4 * kLine,
            q.valid() ? "quality " + fmt("%.2f", q.quality) + " (valid)"
                      : std::string("discarded: ") + discard_reason_text(q.reason),
            kText);

    // Grid and axes.
    const int l = panel.plot_left, t = panel.plot_top;
    for (float x = lo.x; x <= hi.x + 1e-3f; x += kTick) {
      const int px = static_cast<int>(std::lround(panel.to_pixel({x, 0.0f}).x));
      cv.fill(px, t, px + 1, t + plot_h, std::abs(x) < 1e-3f ? kGround : kGrid);
      // +X runs to the left: label every whole metre (and 0.5 when roomy).
      const bool whole = std::abs(x - std::round(x)) < 1e-3f;
      if (whole || px_per_m * kTick > 60.0f) {
        const std::string s = tick_text(x, kTick);
        cv.fill(px, t + plot_h, px + 1, t + plot_h + 5, kAxis);
        cv.text(px - Canvas::text_width(s) / 2, t + plot_h + 8, s, kText);
      }
    }
    for (float z = lo.y; z <= hi.y + 1e-3f; z += kTick) {
      const int py = static_cast<int>(std::lround(panel.to_pixel({0.0f, z}).y));
      cv.fill(l, py, l + plot_w, py + 1, std::abs(z) < 1e-3f ? kGround : kGrid);
      const bool whole = std::abs(z - std::round(z)) < 1e-3f;
      if (whole || px_per_m * kTick > 40.0f) {
        const std::string s = tick_text(z, kTick);
        cv.fill(l - 5, py, l, py + 1, kAxis);
        cv.text(l - 8 - Canvas::text_width(s), py - kTextHeight / 2, s, kText);
      }
    }
    cv.frame(l - 1, t - 1, l + plot_w + 1, t + plot_h + 1, 1, kAxis);
    cv.text(l + plot_w / 2 - Canvas::text_width(xtitle) / 2, t + plot_h + 8 + kLine, xtitle,
            kText);
    cv.text(l + 6, t + 6, ztitle, kText);

    // Footprints under the path.
    const float foot_w = std::max(4.0f, 0.05f * px_per_m);
    for (const Footprint& fp : panel.footprints) {
      const Vec2 pa = panel.to_pixel(fp.ankle), pt = panel.to_pixel(fp.toe);
      const Rgb col = kFootColor[static_cast<int>(fp.side)];
      cv.line(pa.x, pa.y, pt.x, pt.y, foot_w, col);
      cv.disc(pa.x, pa.y, foot_w * 0.8f, col);
    }
    // The path, the seam between the cycles, the facing.
    for (size_t k = 0; k + 1 < panel.path.size(); ++k) {
      const Vec2 a0 = panel.to_pixel(panel.path[k]), a1 = panel.to_pixel(panel.path[k + 1]);
      cv.line(a0.x, a0.y, a1.x, a1.y, 2.0f, kPath);
    }
    const float arrow_m = 0.3f;
    for (size_t k = 0; k < w.facing_points.size(); ++k) {
      const Vec2 from = panel.to_pixel(w.facing_points[k]);
      const Vec2 to = panel.to_pixel(w.facing_points[k] + w.facing_dirs[k] * arrow_m);
      draw_arrow(&cv, from, to, 1.5f, kFacing);
    }
    const Vec2 seam = panel.to_pixel(w.states[2 * n].position);
    cv.disc(seam.x, seam.y, 3.0f, kPath);
    const Vec2 start = panel.to_pixel(panel.path.front());
    cv.disc(start.x, start.y, 6.0f, kBlack);
    cv.disc(start.x, start.y, 3.5f, {255, 255, 255});
    const Vec2 end = panel.to_pixel(panel.path.back());
    cv.disc(end.x, end.y, 5.0f, kPathEnd);
  }
  const int note_y = grid_top + rows * cell_h;
  cv.text(kMargin, note_y, note1, kText);
  cv.text(kMargin, note_y + kLine, note2, kText);
  fig.image = finish("deformations", &cv);
  return fig;
}

}  // namespace gait::figure
