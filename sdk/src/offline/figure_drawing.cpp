// The helpers the concept figures share (figure_drawing.h).
#include "figure_drawing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gait::figure {

using raster::Canvas;
using raster::kTextHeight;
using raster::Rgb;

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  std::string s = buf;
  if (s == "-0" || s == "-0.0" || s == "-0.00") s.erase(0, 1);
  return s;
}

std::string signed_degrees(float rad) {
  const std::string s = fmt("%+.0f", rad * kRadToDeg);
  return s == "+0" || s == "-0" ? "0" : s;
}

Result<std::shared_ptr<const MotionAsset>> prepare(const Cycle& cycle,
                                                   const QualitySettings& settings) {
  if (Status st = cycle.validate(); !st.ok())
    return Status{st.code(), "figures: " + st.message()};
  Result<std::shared_ptr<const MotionAsset>> a = MotionAsset::prepare(cycle, settings);
  if (!a.ok()) return Status{a.status().code(), "figures: " + a.status().message()};
  return a;
}

Status check_params(const DeformParams& p) {
  if (!p.is_finite() || p.stride < 0.0f || !(p.cadence > 0.0f))
    return {StatusCode::kInvalidArgument,
            "figures: deformation parameters must be finite with stride >= 0 and cadence > 0, "
            "got turn " + fmt("%g", p.turn) + ", stride " + fmt("%g", p.stride) + ", facing " +
                fmt("%g", p.facing) + ", cadence " + fmt("%g", p.cadence)};
  return Status::Ok();
}

namespace {

// A step of 1, 2 or 5 x 10^k that cuts `range` into at most `max_ticks` parts.
float nice_step(float range, int max_ticks) {
  if (!(range > 0.0f)) return 1.0f;
  const float raw = range / static_cast<float>(max_ticks);
  const float p = std::pow(10.0f, std::floor(std::log10(raw)));
  for (float m : {1.0f, 2.0f, 5.0f, 10.0f})
    if (m * p >= raw) return m * p;
  return 10.0f * p;
}

}  // namespace

std::string tick_text(float v, float step) {
  if (std::abs(v) < 1e-4f * step) v = 0.0f;
  return step >= 1.0f ? fmt("%.0f", v) : step >= 0.1f ? fmt("%.1f", v) : fmt("%.2f", v);
}

void FramePlot::set_range(float lo, float hi) {
  if (!(hi > lo)) hi = lo + 1.0f;
  y_step = nice_step(hi - lo, 6);
  y_min = std::floor(lo / y_step) * y_step;
  y_max = std::ceil(hi / y_step) * y_step;
  if (!(y_max > y_min)) y_max = y_min + y_step;
}

void FramePlot::draw_axes(Canvas* cv, const std::string& unit_title) const {
  for (float v = y_min; v <= y_max + 0.5f * y_step; v += y_step) {
    const int y = static_cast<int>(std::lround(y_of(v)));
    cv->fill(left, y, left + width, y + 1, std::abs(v) < 1e-4f * y_step ? kGround : kGrid);
    cv->fill(left - 5, y, left, y + 1, kAxis);
    const std::string t = tick_text(v, y_step);
    cv->text(left - 8 - Canvas::text_width(t), y - kTextHeight / 2, t, kText);
  }
  cv->frame(left - 1, top - 1, left + width + 1, top + height + 1, 1, kAxis);
  cv->text(left, top - kLine, unit_title, kText);
}

void FramePlot::draw_curve(Canvas* cv, const std::vector<float>& v, Rgb c, bool dashed) const {
  cv->set_clip(left, top, left + width, top + height + 1);
  for (size_t i = 0; i + 1 < v.size(); ++i) {
    const float x0 = x_of(static_cast<float>(i)), x1 = x_of(static_cast<float>(i + 1));
    if (dashed)
      cv->dashed_line(x0, y_of(v[i]), x1, y_of(v[i + 1]), 2.0f, 5.0f, 4.0f, c);
    else
      cv->line(x0, y_of(v[i]), x1, y_of(v[i + 1]), 2.0f, c);
  }
  if (!dashed)
    for (size_t i = 0; i < v.size(); ++i)
      cv->disc(x_of(static_cast<float>(i)), y_of(v[i]), 2.5f, c);
  cv->clear_clip();
}

FrameAxis frame_axis(int n) {
  FrameAxis a;
  a.frame_px = std::clamp(780 / std::max(n, 1), 4, 24);
  a.left = kMargin + Canvas::text_width("-100") + 14;
  a.width = n * a.frame_px;
  return a;
}

void draw_phase_boundaries(Canvas* cv, const FramePlot& plot, const Cycle& c, Side s) {
  const int n = c.frame_count;
  for (int i = 1; i < n; ++i) {
    if (c.phase(s, i) == c.phase(s, i - 1)) continue;
    const float x = static_cast<float>(plot.left + i * plot.frame_px);
    cv->dashed_line(x, static_cast<float>(plot.top), x, static_cast<float>(plot.top + plot.height),
                    1.0f, 3.0f, 3.0f, kAxis);
  }
}

PhaseStripLayout draw_phase_strip(Canvas* cv, const Cycle& c, Side s, const FrameAxis& ax,
                                  int top, int height) {
  PhaseStripLayout st;
  st.left = ax.left;
  st.top = top;
  st.frame_px = ax.frame_px;
  st.height = height;
  st.frames = c.frame_count;
  for (int i = 0; i < st.frames; ++i) {
    const int x0 = st.left + i * st.frame_px;
    cv->fill(x0, st.top, x0 + st.frame_px, st.top + st.height,
             kPhaseColor[static_cast<int>(c.phase(s, i))]);
  }
  cv->frame(st.left - 1, st.top - 1, st.left + st.frames * st.frame_px + 1,
            st.top + st.height + 1, 1, kAxis);
  // Ticks every 5 (or 10, 20, ...) frames, and frame N: the next cycle's 0.
  int every = 5;
  while (every * st.frame_px < Canvas::text_width("000") + 10) every *= 2;
  const int ty = st.top + st.height + 1;
  for (int i = 0; i <= st.frames; ++i) {
    if (i % every != 0 && i != st.frames) continue;
    // Keep clear of N's label.
    if (i != st.frames &&
        (st.frames - i) * st.frame_px - st.frame_px / 2 < Canvas::text_width("00") + 8)
      continue;
    const int x = st.left + i * st.frame_px + (i == st.frames ? 0 : st.frame_px / 2);
    cv->fill(x, ty, x + 1, ty + 5, kAxis);
    const std::string t = std::to_string(i);
    cv->text(x - Canvas::text_width(t) / 2, ty + 7, t, kText);
  }
  return st;
}

int draw_legend(Canvas* cv, int x, int y, const std::vector<LegendItem>& items) {
  const int sw = 28, sh = 14;
  for (const LegendItem& e : items) {
    const int sy = y + (kTextHeight - sh) / 2;
    const float cy = sy + sh * 0.5f;
    switch (e.kind) {
      case 0: cv->fill(x, sy, x + sw, sy + sh, e.color); break;
      case 1:
        cv->line(x, cy, x + sw, cy, 2.0f, e.color);
        cv->disc(x + sw * 0.5f, cy, 2.5f, e.color);
        break;
      case 2: cv->dashed_line(x, cy, x + sw, cy, 2.0f, 5.0f, 4.0f, e.color); break;
      case 3: cv->disc(x + sw * 0.5f, cy, 5.0f, e.color); break;
      case 4:
        cv->disc(x + sw * 0.5f, cy, 6.0f, e.color);
        cv->disc(x + sw * 0.5f, cy, 3.5f, {255, 255, 255});
        break;
      case 5:
        cv->line(x + 4, cy, x + sw - 2, cy, 6.0f, e.color);
        cv->disc(x + 6, cy, 4.5f, e.color);
        break;
      case 6: cv->line(x, cy, x + sw, cy, 2.0f, e.color); break;
      case 7:
        cv->line(x, cy, x + sw, cy, 2.0f, e.color);
        cv->disc(x + sw * 0.5f, cy, 3.0f, e.color);
        break;
      default: break;
    }
    cv->text(x + sw + 8, y, e.label, kText);
    x += sw + 8 + Canvas::text_width(e.label) + 22;
  }
  return x;
}

int legend_width(const std::vector<LegendItem>& items) {
  int w = 0;
  for (const LegendItem& e : items) w += 28 + 8 + Canvas::text_width(e.label) + 22;
  return w - 22;
}

FigureImage finish(std::string name, Canvas* cv) {
  FigureImage im;
  im.name = std::move(name);
  im.width = cv->width();
  im.height = cv->height();
  im.rgb = cv->release();
  return im;
}

std::string cycle_title(const Cycle& c, const std::string& label) {
  return label + ": " + std::to_string(c.frame_count) + " frames at " + fmt("%.1f", c.fps) +
         " fps = " + fmt("%.2f", c.duration()) + " s";
}

std::vector<PathState> path_states(const Cycle& c, const DeformParams& p) {
  const int n = c.frame_count;
  std::vector<PathState> st(3 * n + 1);
  PathState s;
  st[0] = s;
  for (int k = 0; k < 3 * n; ++k) {
    advance_path(c, p, static_cast<float>(k), static_cast<float>(k + 1), &s);
    st[k + 1] = s;
  }
  const PathState origin = st[n];
  for (PathState& e : st) {
    e.position = rotate_xz(e.position - origin.position, -origin.heading);
    e.heading = wrap_angle(e.heading - origin.heading);
  }
  return st;
}

std::string panel_name(const DeformParams& p) {
  std::vector<std::string> parts;
  if (std::abs(p.turn) > 1e-6f) parts.push_back("turn " + signed_degrees(p.turn) + " deg/cycle");
  if (std::abs(p.stride - 1.0f) > 1e-6f) parts.push_back("stride " + fmt("%.2g", p.stride));
  if (std::abs(p.facing) > 1e-6f) parts.push_back("facing " + signed_degrees(p.facing) + " deg");
  if (std::abs(p.cadence - 1.0f) > 1e-6f) parts.push_back("cadence " + fmt("%.2g", p.cadence));
  if (parts.empty()) return "neutral";
  std::string s;
  for (const std::string& e : parts) s += (s.empty() ? "" : ", ") + e;
  return s;
}

const char* discard_reason_text(DiscardReason r) {
  switch (r) {
    case DiscardReason::kNone: return "valid";
    case DiscardReason::kIk: return "IK (feet out of reach)";
    case DiscardReason::kContinuity: return "continuity (joint jump)";
    case DiscardReason::kCollision: return "collision (legs touch)";
  }
  return "unknown";
}

void draw_heading(Canvas* cv, const std::string& title, const std::string& subtitle) {
  cv->text(kMargin, kMargin, title, kBlack);
  cv->text(kMargin, kMargin + kLine, subtitle, kText);
}

void draw_foot_title(Canvas* cv, int y, Side side) {
  cv->text(kMargin, y, std::string(side == Side::kRight ? "Right" : "Left") + " foot", kBlack);
}

std::vector<LegendItem> phase_legend() {
  std::vector<LegendItem> legend;
  for (int p = 0; p < kFootPhaseCount; ++p)
    legend.push_back({foot_phase_name(static_cast<FootPhase>(p)), kPhaseColor[p], 0});
  return legend;
}

FramePlot frame_plot(const FrameAxis& ax, int top, int height) {
  FramePlot plot;
  plot.left = ax.left;
  plot.width = ax.width;
  plot.frame_px = ax.frame_px;
  plot.top = top;
  plot.height = height;
  return plot;
}

void draw_frame_axes(Canvas* cv, FramePlot* plot, float lo, float hi,
                     const std::string& unit_title, const Cycle& c, Side s) {
  plot->set_range(lo, hi);
  plot->draw_axes(cv, unit_title);
  draw_phase_boundaries(cv, *plot, c, s);
}

}  // namespace gait::figure
