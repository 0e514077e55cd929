// The concept figures of docs/concepts.md: foot phases, deformations and
// foot repair, drawn with the runtime's own functions.
#include "gait/offline/figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "canvas.h"
#include "gait/runtime/motion_asset.h"

namespace gait {

using raster::Canvas;
using raster::kTextHeight;
using raster::Rgb;

namespace {

constexpr float kRadToDeg = 180.0f / kPi;
constexpr int kMargin = 16;
constexpr int kLine = kTextHeight + 8;  // one line of text with its spacing (pixels)
constexpr int kMaxPanels = 8;

// Phase strips: light swing, warm settling, strong planted, cool heel rise.
constexpr Rgb kPhaseColor[kFootPhaseCount] = {
    {158, 202, 225},  // Flying
    {253, 174, 97},   // Landing
    {35, 139, 69},    // Supporting
    {128, 100, 162},  // Departing
};
constexpr Rgb kFootColor[kSideCount] = {
    {31, 119, 180},  // left: blue
    {214, 39, 40},   // right: red
};
constexpr Rgb kPathEnd{190, 0, 140};
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kText{30, 30, 30};
constexpr Rgb kAxis{120, 120, 120};
constexpr Rgb kGrid{228, 228, 228};
constexpr Rgb kGround{170, 170, 170};
constexpr Rgb kPath{60, 60, 60};
constexpr Rgb kFacing{110, 110, 110};
constexpr Rgb kAnkle{30, 30, 120};
constexpr Rgb kToe{200, 90, 0};
constexpr Rgb kFk{150, 150, 150};

FigureColor to_figure(Rgb c) { return {c.r, c.g, c.b}; }

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  std::string s = buf;
  if (s == "-0" || s == "-0.0" || s == "-0.00") s.erase(0, 1);
  return s;
}

// "+90" / "-30" / "0" degrees.
std::string signed_degrees(float rad) {
  const std::string s = fmt("%+.0f", rad * kRadToDeg);
  return s == "+0" || s == "-0" ? "0" : s;
}

// The cycle as the runtime sees it: MotionAsset::prepare() checks it and
// derives the root-space model poses, the phase timelines and the leg
// geometry that the figures draw.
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

// A step of 1, 2 or 5 x 10^k that cuts `range` into at most `max_ticks` parts.
float nice_step(float range, int max_ticks) {
  if (!(range > 0.0f)) return 1.0f;
  const float raw = range / static_cast<float>(max_ticks);
  const float p = std::pow(10.0f, std::floor(std::log10(raw)));
  for (float m : {1.0f, 2.0f, 5.0f, 10.0f})
    if (m * p >= raw) return m * p;
  return 10.0f * p;
}

std::string tick_text(float v, float step) {
  if (std::abs(v) < 1e-4f * step) v = 0.0f;
  return step >= 1.0f ? fmt("%.0f", v) : step >= 0.1f ? fmt("%.1f", v) : fmt("%.2f", v);
}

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
  void set_range(float lo, float hi) {
    if (!(hi > lo)) hi = lo + 1.0f;
    y_step = nice_step(hi - lo, 6);
    y_min = std::floor(lo / y_step) * y_step;
    y_max = std::ceil(hi / y_step) * y_step;
    if (!(y_max > y_min)) y_max = y_min + y_step;
  }
  void draw_axes(Canvas* cv, const std::string& unit_title) const {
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
  // A curve through (i, v[i]) for frames 0..N-1, with a dot at each frame.
  // Clipped to the plot: what runs past y_max leaves through the top.
  void draw_curve(Canvas* cv, const std::vector<float>& v, Rgb c, bool dashed) const {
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
};

// Phase boundaries of one foot as dotted verticals through a plot.
void draw_phase_boundaries(Canvas* cv, const FramePlot& plot, const Cycle& c, Side s) {
  const int n = c.frame_count;
  for (int i = 1; i < n; ++i) {
    if (c.phase(s, i) == c.phase(s, i - 1)) continue;
    const float x = static_cast<float>(plot.left + i * plot.frame_px);
    cv->dashed_line(x, static_cast<float>(plot.top), x, static_cast<float>(plot.top + plot.height),
                    1.0f, 3.0f, 3.0f, kAxis);
  }
}

// The coloured strip of one foot's phases and the frame ticks under it.
// Returns the y below the tick labels.
int draw_phase_strip(Canvas* cv, const Cycle& c, Side s, const PhaseStripLayout& st) {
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
  return ty + 7 + kTextHeight;
}

// Swatches and line keys in one row from (x, y). Returns the row's right edge.
struct LegendItem {
  std::string label;
  Rgb color;
  int kind;  // 0 swatch, 1 line with dots, 2 dashed line, 3 disc, 4 ring, 5 footprint, 6 line, 7 dot
};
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

std::string cycle_title(const Cycle& c, const std::string& label) {
  return label + ": " + std::to_string(c.frame_count) + " frames at " + fmt("%.1f", c.fps) +
         " fps = " + fmt("%.2f", c.duration()) + " s";
}

// The feet in the order the figures show them: right (the cycle starts with
// it Flying), then left.
constexpr Side kFootOrder[kSideCount] = {Side::kRight, Side::kLeft};

// Layout of the frame axis shared by the phase and foot repair figures.
struct FrameAxis {
  int left = 0;      // x of frame 0's column
  int frame_px = 1;
  int width = 0;     // N * frame_px
};
FrameAxis frame_axis(int n) {
  FrameAxis a;
  a.frame_px = std::clamp(780 / std::max(n, 1), 4, 24);
  a.left = kMargin + Canvas::text_width("-100") + 14;
  a.width = n * a.frame_px;
  return a;
}

int tip_joint(const MotionAsset& a, Side s) {
  return a.leg(s).tip;
}

}  // namespace

FigureColor FigureImage::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) return {255, 255, 255};
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  if (i + 2 >= rgb.size()) return {255, 255, 255};
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

FigureColor figure_phase_color(FootPhase phase) {
  const int i = static_cast<int>(phase);
  return i >= 0 && i < kFootPhaseCount ? to_figure(kPhaseColor[i]) : FigureColor{};
}
FigureColor figure_foot_color(Side side) { return to_figure(kFootColor[static_cast<int>(side)]); }
FigureColor figure_path_end_color() { return to_figure(kPathEnd); }

std::vector<DeformParams> default_deformation_panels() {
  return {
      {0.0f, 1.0f, 0.0f, 1.0f},
      {kPi / 2.0f, 1.0f, 0.0f, 1.0f},
      {0.0f, 0.6f, 0.0f, 1.0f},
      {0.0f, 1.0f, kPi / 6.0f, 1.0f},
  };
}

// ---------------------------------------------------------------------------
// phases.png

Result<PhaseFigure> render_phase_figure(const Cycle& cycle, const std::string& label) {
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
  std::vector<LegendItem> legend;
  for (int p = 0; p < kFootPhaseCount; ++p)
    legend.push_back({foot_phase_name(static_cast<FootPhase>(p)), kPhaseColor[p], 0});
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
  cv.text(kMargin, kMargin, title, kBlack);
  cv.text(kMargin, kMargin + kLine, subtitle, kText);
  draw_legend(&cv, kMargin, legend_y, legend);

  PhaseFigure fig;
  int y = block_top;
  for (Side side : kFootOrder) {
    const int s = static_cast<int>(side);
    cv.text(kMargin, y, std::string(side == Side::kRight ? "Right" : "Left") + " foot", kBlack);
    FramePlot plot;
    plot.left = ax.left;
    plot.width = ax.width;
    plot.frame_px = ax.frame_px;
    plot.top = y + 2 * kLine;
    plot.height = plot_h;
    plot.set_range(lo, hi);
    plot.draw_axes(&cv, "height above the ground (cm, root space)");
    draw_phase_boundaries(&cv, plot, c, side);
    if (has_toe) plot.draw_curve(&cv, toe[s], kToe, false);
    plot.draw_curve(&cv, ankle[s], kAnkle, false);

    PhaseStripLayout& st = fig.strips[s];
    st.left = ax.left;
    st.top = plot.top + plot_h + 6;
    st.frame_px = ax.frame_px;
    st.height = strip_h;
    st.frames = n;
    draw_phase_strip(&cv, c, side, st);
    y += block_h;
  }
  cv.text(ax.left, y, xtitle, kText);
  fig.image = finish("phases", &cv);
  return fig;
}

// ---------------------------------------------------------------------------
// deformations.png

namespace {

// Path states at the whole frames -N..2N of constant p, as the runtime
// integrates them (advance_path), then moved so that frame 0 is at the
// origin heading +Z. One cycle before frame 0 is kept for the feet that are
// already planted when the first cycle starts. advance_path turns each step
// by the current heading, so moving every state rigidly is the same as
// starting the integration at frame 0.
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

Vec2 ground(const Vec3& v) { return {v.x, v.z}; }

struct PanelWorld {
  std::vector<PathState> states;  // frames -N..2N (index k + N)
  std::vector<Vec2> facing_points;
  std::vector<Vec2> facing_dirs;
};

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

Result<DeformationFigure> render_deformation_figure(const Cycle& cycle, const std::string& label,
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
  cv.text(kMargin, kMargin, title, kBlack);
  cv.text(kMargin, kMargin + kLine, subtitle, kText);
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

// ---------------------------------------------------------------------------
// foot_repair.png

Result<FootRepairFigure> render_foot_repair_figure(const Cycle& cycle, const std::string& label,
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
  std::vector<LegendItem> legend;
  for (int p = 0; p < kFootPhaseCount; ++p)
    legend.push_back({foot_phase_name(static_cast<FootPhase>(p)), kPhaseColor[p], 0});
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
  cv.text(kMargin, kMargin, title, kBlack);
  cv.text(kMargin, kMargin + kLine, subtitle, kText);
  draw_legend(&cv, kMargin, legend_y, legend);

  int y = block_top;
  for (Side side : kFootOrder) {
    const int s = static_cast<int>(side);
    cv.text(kMargin, y, std::string(side == Side::kRight ? "Right" : "Left") + " foot", kBlack);
    FramePlot hp;
    hp.left = ax.left;
    hp.width = ax.width;
    hp.frame_px = ax.frame_px;
    hp.top = y + 2 * kLine;
    hp.height = plot_h;
    hp.set_range(h_lo, h_hi);
    hp.draw_axes(&cv, "ankle height (cm)");
    draw_phase_boundaries(&cv, hp, c, side);
    // FK on top: where the two agree its dashes still show.
    hp.draw_curve(&cv, rep_h[s], kAnkle, false);
    hp.draw_curve(&cv, fk_h[s], kFk, true);

    FramePlot vp = hp;
    vp.top = hp.top + plot_h + 10 + kLine;
    // The planted feet are the story: the swing (m/s) runs off the top.
    vp.set_range(0.0f, std::min(v_hi, kSpeedAxisMax));
    vp.draw_axes(&cv, v_hi > kSpeedAxisMax
                          ? "ankle ground speed (m/s; the swing runs off the top)"
                          : "ankle ground speed (m/s)");
    draw_phase_boundaries(&cv, vp, c, side);
    vp.draw_curve(&cv, rep_v[s], kAnkle, false);
    vp.draw_curve(&cv, fk_v[s], kFk, true);

    PhaseStripLayout& st = fig.strips[s];
    st.left = ax.left;
    st.top = vp.top + plot_h + 6;
    st.frame_px = ax.frame_px;
    st.height = strip_h;
    st.frames = n;
    draw_phase_strip(&cv, c, side, st);
    y += block_h;
  }
  cv.text(ax.left, y, xtitle, kText);
  fig.image = finish("foot_repair", &cv);
  return fig;
}

// ---------------------------------------------------------------------------
// All of them, and files.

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
