// Coverage statistics and PNG maps of a bake's quality samples.
#include "gait/offline/quality_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "canvas.h"
#include "gait/runtime/envelope.h"
#include "gait/runtime/param_index.h"

namespace gait {

const char* param_axis_name(ParamAxisId axis) {
  switch (axis) {
    case ParamAxisId::kTurn: return "turn";
    case ParamAxisId::kStride: return "stride";
    case ParamAxisId::kFacing: return "facing";
    case ParamAxisId::kCadence: return "cadence";
  }
  return "unknown";
}

namespace {

constexpr float kRadToDeg = 180.0f / kPi;

// The same names as discard_reason_name(), kept local so reports do not
// depend on the quality module's object file.
const char* reason_name(int reason) {
  static const char* const kNames[kDiscardReasonCount] = {"none", "ik", "continuity",
                                                          "collision"};
  return reason >= 0 && reason < kDiscardReasonCount ? kNames[reason] : "unknown";
}

const ParamAxis& axis_of(const ParamBox& box, int axis) {
  switch (axis) {
    case 0: return box.turn;
    case 1: return box.stride;
    case 2: return box.facing;
    default: return box.cadence;
  }
}

float param_of(const DeformParams& p, int axis) {
  switch (axis) {
    case 0: return p.turn;
    case 1: return p.stride;
    case 2: return p.facing;
    default: return p.cadence;
  }
}

// Where a run's parameters sit when nothing is asked of them.
constexpr float kNeutralValue[kParamAxisCount] = {0.0f, 1.0f, 0.0f, 1.0f};

// The grid value nearest the neutral value of the axis (first on ties).
int neutral_index(const ParamAxis& a, float neutral) {
  int best = 0;
  float best_d = std::abs(a.value(0) - neutral);
  for (int i = 1; i < a.count; ++i) {
    const float d = std::abs(a.value(i) - neutral);
    if (d < best_d) {
      best = i;
      best_d = d;
    }
  }
  return best;
}

// Parameters written by the bake are box values, up to float rounding.
float grid_tolerance(const ParamAxis& a) { return 1e-4f * (1.0f + std::abs(a.max - a.min)); }

// The grid index whose value is v, or -1 when v is off the grid.
int index_on_grid(const ParamAxis& a, float v) {
  if (!std::isfinite(v)) return -1;
  int i = 0;
  if (a.count > 1 && a.max != a.min) {
    const float t = (v - a.min) / (a.max - a.min) * static_cast<float>(a.count - 1);
    i = static_cast<int>(std::lround(t));
    if (i < 0 || i >= a.count) return -1;
  }
  return std::abs(a.value(i) - v) <= grid_tolerance(a) ? i : -1;
}

bool box_is_sane(const ParamBox& box) {
  for (int a = 0; a < kParamAxisCount; ++a) {
    const ParamAxis& ax = axis_of(box, a);
    if (ax.count < 1 || !std::isfinite(ax.min) || !std::isfinite(ax.max)) return false;
  }
  return true;
}

int64_t grid_count64(const ParamBox& box) {
  int64_t n = 1;
  for (int a = 0; a < kParamAxisCount; ++a) n *= axis_of(box, a).count;
  return n;
}

bool reason_in_range(DiscardReason r) {
  return static_cast<int>(r) < kDiscardReasonCount;  // uint8_t: never negative
}

void widen(SpeedRange* r, float speed) {
  if (!std::isfinite(speed)) return;
  if (!r->any) {
    r->min_mps = r->max_mps = speed;
    r->any = true;
  } else {
    r->min_mps = std::min(r->min_mps, speed);
    r->max_mps = std::max(r->max_mps, speed);
  }
}

}  // namespace

Coverage compute_coverage(const MotionAsset& asset) {
  const Cycle& c = asset.cycle();
  const float seconds = c.duration();
  return compute_coverage(asset.box(), asset.samples(), seconds,
                          seconds > 0.0f ? c.cycle_length() / seconds : 0.0f);
}

Coverage compute_coverage(const ParamBox& box, std::span<const QualitySample> samples,
                          float cycle_seconds, float neutral_speed) {
  Coverage c;
  for (int a = 0; a < kParamAxisCount; ++a)
    c.per_axis[a].axis = param_axis_name(static_cast<ParamAxisId>(a));

  c.samples = static_cast<int>(samples.size());
  for (const QualitySample& s : samples) {
    if (s.valid()) ++c.valid;
    if (reason_in_range(s.reason)) ++c.discarded[static_cast<int>(s.reason)];
  }
  c.valid_fraction = c.samples > 0 ? static_cast<float>(c.valid) / c.samples : 0.0f;
  const EnvelopeTolerances tolerances =
      envelope_tolerances(box, cycle_seconds, neutral_speed, ParamIndexOptions{});
  {
    const MotionRange straight = speed_range(samples, 0.0f, tolerances, 0.0f);
    c.neutral_speed = {0.0f, straight.min, straight.max, straight.sample_count > 0};
  }
  const bool whole_grid =
      box_is_sane(box) && static_cast<int64_t>(samples.size()) >= grid_count64(box);
  // The coverage curve, and the terms over the grid (or every sample).
  {
    const std::span<const QualitySample> base =
        whole_grid ? samples.first(static_cast<size_t>(box.grid_count())) : samples;
    for (float q : kCoverageQualities) {
      QualityCoverage qc;
      qc.min_quality = q;
      for (const QualitySample& s : samples) qc.samples += qualifies(s, q);
      int in_base = 0;
      for (const QualitySample& s : base) in_base += qualifies(s, q);
      qc.valid_fraction = base.empty() ? 0.0f : static_cast<float>(in_base) / base.size();
      const MotionRange r = speed_range(samples, q, tolerances, 0.0f);
      qc.speed = {0.0f, r.min, r.max, r.sample_count > 0};
      c.by_quality.push_back(qc);
    }
    int valid = 0;
    for (const QualitySample& s : base) {
      for (int t = 0; t < kQualityTermCount; ++t)
        c.mean_term[t] += term_value(s.terms, static_cast<QualityTerm>(t));
      if (!s.valid()) continue;
      ++valid;
      int lowest = 0;
      for (int t = 1; t < kQualityTermCount; ++t)
        if (term_value(s.terms, static_cast<QualityTerm>(t)) <
            term_value(s.terms, static_cast<QualityTerm>(lowest)))
          lowest = t;
      c.limiting_share[lowest] += 1.0f;
    }
    for (int t = 0; t < kQualityTermCount; ++t) {
      if (!base.empty()) c.mean_term[t] /= static_cast<float>(base.size());
      if (valid > 0) c.limiting_share[t] /= static_cast<float>(valid);
    }
  }

  if (!whole_grid) return c;

  // Per-axis valid fractions over the grid.
  const int grid = box.grid_count();
  c.grid_samples = grid;
  int grid_valid = 0;
  std::vector<int> valid_at[kParamAxisCount];
  for (int a = 0; a < kParamAxisCount; ++a) valid_at[a].assign(axis_of(box, a).count, 0);
  for (int it = 0; it < box.turn.count; ++it)
    for (int is = 0; is < box.stride.count; ++is)
      for (int ifc = 0; ifc < box.facing.count; ++ifc)
        for (int ic = 0; ic < box.cadence.count; ++ic) {
          if (!samples[box.grid_index(it, is, ifc, ic)].valid()) continue;
          ++grid_valid;
          ++valid_at[0][it];
          ++valid_at[1][is];
          ++valid_at[2][ifc];
          ++valid_at[3][ic];
        }
  c.grid_valid_fraction = static_cast<float>(grid_valid) / grid;
  for (int a = 0; a < kParamAxisCount; ++a) {
    const ParamAxis& ax = axis_of(box, a);
    const float per_value = static_cast<float>(grid / ax.count);  // samples at one value
    for (int i = 0; i < ax.count; ++i) {
      c.per_axis[a].values.push_back(ax.value(i));
      c.per_axis[a].valid_fraction.push_back(valid_at[a][i] / per_value);
    }
  }

  // Speed ranges: every sample (refinement too) that sits on a turn or
  // facing grid value with the other of the two neutral.
  const int nt = neutral_index(box.turn, kNeutralValue[0]);
  const int ns = neutral_index(box.stride, kNeutralValue[1]);
  const int nf = neutral_index(box.facing, kNeutralValue[2]);
  const int nc = neutral_index(box.cadence, kNeutralValue[3]);
  c.speed_by_turn_rate.resize(box.turn.count);
  c.speed_by_facing.resize(box.facing.count);
  for (int it = 0; it < box.turn.count; ++it)
    c.speed_by_turn_rate[it].key = samples[box.grid_index(it, ns, nf, nc)].outcome.turn_rate;
  for (int ifc = 0; ifc < box.facing.count; ++ifc)
    c.speed_by_facing[ifc].key = samples[box.grid_index(nt, ns, ifc, nc)].outcome.facing_offset;
  for (const QualitySample& s : samples) {
    if (!s.valid()) continue;
    const int it = index_on_grid(box.turn, s.params.turn);
    const int ifc = index_on_grid(box.facing, s.params.facing);
    if (it < 0 || ifc < 0) continue;
    if (ifc == nf) widen(&c.speed_by_turn_rate[it], s.outcome.speed_along);
    if (it == nt) widen(&c.speed_by_facing[ifc], s.outcome.speed_along);
  }
  return c;
}

namespace {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string percent(float f) { return fmt("%.1f %%", 100.0 * f); }

std::string speed_cell(const SpeedRange& r) {
  if (!r.any) return "none";
  return fmt("%.2f", r.min_mps) + " – " + fmt("%.2f", r.max_mps);
}

bool is_angle_axis(int a) { return a == 0 || a == 2; }

const char* axis_heading(int a) {
  static const char* const kHeadings[kParamAxisCount] = {
      "turn per cycle (deg)", "stride (x source)", "facing offset (deg)",
      "cadence (x source rate)"};
  return kHeadings[a];
}

// Degrees for angles, scale units (at least one decimal) otherwise.
std::string axis_value_text(int a, float v) {
  if (is_angle_axis(a)) {
    std::string s = fmt("%.0f", v * kRadToDeg);
    return s == "-0" ? "0" : s;
  }
  std::string s = fmt("%.2f", v);
  while (s.size() > 3 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  return s;
}

}  // namespace

std::string coverage_table_markdown(const Coverage& c) {
  std::ostringstream o;
  o << "| coverage | |\n|---|---:|\n";
  o << "| samples | " << c.samples << " (grid " << c.grid_samples << ", refinement "
    << std::max(0, c.samples - c.grid_samples) << ") |\n";
  o << "| valid | " << c.valid << " (" << percent(c.valid_fraction) << ") |\n";
  o << "| valid share of the grid | " << percent(c.grid_valid_fraction) << " |\n";
  static const char* const kReasonText[kDiscardReasonCount] = {
      "", "IK (feet out of reach)", "continuity (joint jump)", "collision (legs)"};
  for (int r = 1; r < kDiscardReasonCount; ++r)
    o << "| discarded: " << kReasonText[r] << " | " << c.discarded[r] << " |\n";
  o << "| straight walking, valid speed (m/s) | " << speed_cell(c.neutral_speed) << " |\n";
  if (!c.by_quality.empty()) {
    o << "\n**Coverage by minimum quality** (share of the grid that qualifies; samples, grid "
         "and refinement, and their share of those at 0.5 or more; straight-walk speed "
         "range)\n\n";
    o << "| min quality | valid | samples | of those at 0.5 | straight walking (m/s) |\n"
         "|---:|---:|---:|---:|---|\n";
    const int at_half = c.by_quality.front().samples;
    for (const QualityCoverage& q : c.by_quality)
      o << "| " << fmt("%.2f", q.min_quality) << " | " << percent(q.valid_fraction) << " | "
        << q.samples << " | "
        << (at_half > 0 ? percent(static_cast<float>(q.samples) / at_half) : std::string("-"))
        << " | " << speed_cell(q.speed) << " |\n";
    o << "\n**Quality terms** (mean over the grid; share of valid samples each one limits)\n\n";
    o << "| term | mean | limits |\n|---|---:|---:|\n";
    for (int t = 0; t < kQualityTermCount; ++t)
      o << "| " << quality_term_name(static_cast<QualityTerm>(t)) << " | "
        << fmt("%.3f", c.mean_term[t]) << " | " << percent(c.limiting_share[t]) << " |\n";
  }

  const AxisCoverage& turn = c.per_axis[0];
  if (!c.speed_by_turn_rate.empty()) {
    o << "\n**Valid speed by turn rate** (no facing offset; any stride and cadence)\n\n";
    o << "| turn per cycle (deg) | turn rate (deg/s) | valid speed (m/s) |\n|---:|---:|---|\n";
    for (size_t i = 0; i < c.speed_by_turn_rate.size(); ++i) {
      const SpeedRange& r = c.speed_by_turn_rate[i];
      o << "| " << (i < turn.values.size() ? axis_value_text(0, turn.values[i]) : "?") << " | "
        << fmt("%.1f", r.key * kRadToDeg) << " | " << speed_cell(r) << " |\n";
    }
  }
  if (!c.speed_by_facing.empty()) {
    o << "\n**Valid speed by facing offset** (no turn; any stride and cadence)\n\n";
    o << "| facing offset (deg) | valid speed (m/s) |\n|---:|---|\n";
    for (const SpeedRange& r : c.speed_by_facing)
      o << "| " << axis_value_text(2, r.key) << " | " << speed_cell(r) << " |\n";
  }
  for (int a = 0; a < kParamAxisCount; ++a) {
    const AxisCoverage& ac = c.per_axis[a];
    if (ac.values.empty()) continue;
    o << "\n**Valid fraction by " << ac.axis << "** (over all other axes)\n\n";
    o << "| " << axis_heading(a) << " | valid |\n|---:|---:|\n";
    for (size_t i = 0; i < ac.values.size() && i < ac.valid_fraction.size(); ++i)
      o << "| " << axis_value_text(a, ac.values[i]) << " | " << percent(ac.valid_fraction[i])
        << " |\n";
  }
  return o.str();
}

nlohmann::json coverage_json(const Coverage& c) {
  using nlohmann::json;
  json j;
  j["samples"] = c.samples;
  j["valid"] = c.valid;
  j["valid_fraction"] = c.valid_fraction;
  j["grid_samples"] = c.grid_samples;
  j["grid_valid_fraction"] = c.grid_valid_fraction;
  json d = json::object();
  for (int r = 1; r < kDiscardReasonCount; ++r) d[reason_name(r)] = c.discarded[r];
  j["discarded"] = d;
  json axes = json::object();
  for (const AxisCoverage& ac : c.per_axis)
    axes[ac.axis] = {{"values", ac.values}, {"valid_fraction", ac.valid_fraction}};
  j["per_axis"] = axes;
  auto range = [](const SpeedRange& r, const char* key_name) {
    json e = {{key_name, r.key}, {"any", r.any}};
    if (r.any) {
      e["min_mps"] = r.min_mps;
      e["max_mps"] = r.max_mps;
    } else {
      e["min_mps"] = nullptr;
      e["max_mps"] = nullptr;
    }
    return e;
  };
  json by_turn = json::array();
  const std::vector<float>& turns = c.per_axis[0].values;
  for (size_t i = 0; i < c.speed_by_turn_rate.size(); ++i) {
    json e = range(c.speed_by_turn_rate[i], "turn_rate_rad_s");
    if (i < turns.size()) e["turn_rad"] = turns[i];
    by_turn.push_back(e);
  }
  j["speed_by_turn_rate"] = by_turn;
  json by_facing = json::array();
  for (const SpeedRange& r : c.speed_by_facing) by_facing.push_back(range(r, "facing_rad"));
  j["speed_by_facing"] = by_facing;
  j["neutral_speed"] = range(c.neutral_speed, "turn_rate_rad_s");
  json curve = json::array();
  for (const QualityCoverage& q : c.by_quality) {
    json e;
    e["min_quality"] = q.min_quality;
    e["valid_fraction"] = q.valid_fraction;
    e["speed_range_mps"] = q.speed.any ? json::array({q.speed.min_mps, q.speed.max_mps})
                                       : json::array();
    e["samples"] = q.samples;
    curve.push_back(e);
  }
  j["by_quality"] = curve;
  json terms = json::object();
  for (int t = 0; t < kQualityTermCount; ++t)
    terms[quality_term_name(static_cast<QualityTerm>(t))] = {
        {"mean", c.mean_term[t]}, {"limiting_share", c.limiting_share[t]}};
  j["terms"] = terms;
  return j;
}

Status check_quality_grid(const ParamBox& box, std::span<const QualitySample> samples) {
  for (int a = 0; a < kParamAxisCount; ++a) {
    const ParamAxis& ax = axis_of(box, a);
    const char* name = param_axis_name(static_cast<ParamAxisId>(a));
    if (ax.count < 1)
      return {StatusCode::kInvalidArgument, std::string("ParamBox.") + name +
                                                ".count: expected >= 1, got " +
                                                std::to_string(ax.count)};
    if (!std::isfinite(ax.min) || !std::isfinite(ax.max))
      return {StatusCode::kInvalidArgument,
              std::string("ParamBox.") + name + ": expected finite min and max"};
  }
  if (samples.empty())
    return {StatusCode::kInvalidArgument, "quality samples: expected a baked grid, got none"};
  const int64_t grid = grid_count64(box);
  if (static_cast<int64_t>(samples.size()) < grid) {
    std::ostringstream o;
    o << "quality samples: expected at least the grid of " << grid << " (turn "
      << box.turn.count << " x stride " << box.stride.count << " x facing " << box.facing.count
      << " x cadence " << box.cadence.count << "), got " << samples.size();
    return {StatusCode::kInvalidArgument, o.str()};
  }
  for (int it = 0; it < box.turn.count; ++it)
    for (int is = 0; is < box.stride.count; ++is)
      for (int ifc = 0; ifc < box.facing.count; ++ifc)
        for (int ic = 0; ic < box.cadence.count; ++ic) {
          const int index = box.grid_index(it, is, ifc, ic);
          const QualitySample& s = samples[index];
          const int idx[kParamAxisCount] = {it, is, ifc, ic};
          for (int a = 0; a < kParamAxisCount; ++a) {
            const ParamAxis& ax = axis_of(box, a);
            const float want = ax.value(idx[a]);
            const float got = param_of(s.params, a);
            if (!(std::abs(got - want) <= grid_tolerance(ax))) {
              std::ostringstream o;
              o << "quality sample " << index << ": " << param_axis_name(ParamAxisId(a))
                << " expected the grid value " << want << ", got " << got
                << " (samples from another ParamBox?)";
              return {StatusCode::kInvalidArgument, o.str()};
            }
          }
        }
  return Status::Ok();
}

// ---------------------------------------------------------------------------
// Rendering.

namespace {

using raster::Canvas;
using raster::kTextHeight;
using raster::Rgb;

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kText{30, 30, 30};
constexpr Rgb kGridGap{215, 215, 215};
constexpr Rgb kQualityLow{204, 236, 196};  // valid, quality 0
constexpr Rgb kQualityHigh{0, 90, 30};     // valid, quality 1
constexpr Rgb kReasonColor[kDiscardReasonCount] = {
    {0, 0, 0},       // unused: valid cells are shaded by quality
    {215, 40, 40},   // IK: red
    {180, 50, 190},  // continuity: magenta
    {40, 90, 220},   // collision: blue
};
constexpr Rgb kUnknownReason{150, 150, 150};

constexpr int kMargin = 16;

Rgb lerp(Rgb a, Rgb b, float t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f);
  auto mix = [t](uint8_t x, uint8_t y) {
    return static_cast<uint8_t>(std::lround(x + (static_cast<float>(y) - x) * t));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

// What a map shows: the quality (kQualityView) or one graded term.
constexpr int kQualityView = -1;

Rgb cell_color(const QualitySample& s, int view) {
  // A term map shades every cell by its term, discarded or not: the term
  // shows how close each sample is to that edge, the failed ones included.
  if (view != kQualityView)
    return lerp(kQualityLow, kQualityHigh, term_value(s.terms, static_cast<QualityTerm>(view)));
  if (s.valid()) return lerp(kQualityLow, kQualityHigh, s.quality);
  if (!reason_in_range(s.reason)) return kUnknownReason;
  return kReasonColor[static_cast<int>(s.reason)];
}

std::string map_name(int xa, int ya, int view) {
  std::string name = std::string(param_axis_name(ParamAxisId(xa))) + "_x_" +
                     param_axis_name(ParamAxisId(ya));
  if (view != kQualityView) name = std::string(quality_term_name(QualityTerm(view))) + "_" + name;
  return name;
}

// The ticks to label: every k-th value counted from the neutral one, so the
// neutral value always carries a label; k keeps labels from overlapping.
std::vector<int> tick_indices(int count, int neutral, int cell_px, int label_extent) {
  const int k = std::max(1, (label_extent + cell_px - 1) / cell_px);
  std::vector<int> out;
  for (int i = 0; i < count; ++i)
    if (((i - neutral) % k + k) % k == 0) out.push_back(i);
  return out;
}

struct LegendEntry {
  std::string label;
  int kind;  // 0 quality gradient, 1 swatch, 2 neutral marker, 3 the gradient's scale
  Rgb color;
};

MapImage render_slice(const ParamBox& box, std::span<const QualitySample> samples, int xa,
                      int ya, const int neutral[kParamAxisCount], int view) {
  const ParamAxis& ax = axis_of(box, xa);
  const ParamAxis& ay = axis_of(box, ya);
  MapImage m;
  m.name = map_name(xa, ya, view);
  m.columns = ax.count;
  m.rows = ay.count;
  m.cell_px = std::clamp(480 / std::max(m.columns, m.rows), 16, 24);

  // The two fixed axes and what they are fixed at.
  std::string fixed;
  for (int a = 0; a < kParamAxisCount; ++a) {
    if (a == xa || a == ya) continue;
    if (!fixed.empty()) fixed += ", ";
    fixed += std::string(param_axis_name(ParamAxisId(a))) + " " +
             axis_value_text(a, axis_of(box, a).value(neutral[a])) +
             (is_angle_axis(a) ? " deg" : "");
  }
  std::string what = "Quality";
  if (view != kQualityView) {
    what = quality_term_name(QualityTerm(view));
    what[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(what[0])));
    what += " term";
  }
  const std::string title = what + ": " + param_axis_name(ParamAxisId(xa)) + " x " +
                            param_axis_name(ParamAxisId(ya)) + "  (" + fixed + ")";

  auto sample_at = [&](int i, int j) -> const QualitySample& {
    int idx[kParamAxisCount] = {neutral[0], neutral[1], neutral[2], neutral[3]};
    idx[xa] = i;
    idx[ya] = j;
    return samples[box.grid_index(idx[0], idx[1], idx[2], idx[3])];
  };
  int valid_cells = 0;
  bool unknown_seen = false;
  for (int i = 0; i < m.columns; ++i)
    for (int j = 0; j < m.rows; ++j) {
      const QualitySample& s = sample_at(i, j);
      if (s.valid()) ++valid_cells;
      if (!reason_in_range(s.reason)) unknown_seen = true;
    }

  // Legend: every colour that the map can show, so maps compare at a glance.
  std::vector<LegendEntry> legend;
  if (view == kQualityView) {
    legend.push_back({"valid: quality 0 to 1", 0, kBlack});
    legend.push_back({"", 3, kBlack});
    legend.push_back({"IK: foot out of reach", 1, kReasonColor[1]});
    legend.push_back({"continuity: joint jump", 1, kReasonColor[2]});
    legend.push_back({"collision: legs touch", 1, kReasonColor[3]});
    if (unknown_seen) legend.push_back({"unknown reason", 1, kUnknownReason});
  } else {
    legend.push_back({std::string(quality_term_name(QualityTerm(view))) + " 0 to 1, every cell", 0,
                      kBlack});
    legend.push_back({"", 3, kBlack});
  }
  legend.push_back({"neutral cell", 2, kBlack});
  const std::string slice_count = std::to_string(valid_cells) + " of " +
                                  std::to_string(m.columns * m.rows) + " cells valid";

  // Layout (pixels).
  std::vector<std::string> xlabels(m.columns), ylabels(m.rows);
  int xlabel_w = 0, ylabel_w = 0;
  for (int i = 0; i < m.columns; ++i) {
    xlabels[i] = axis_value_text(xa, ax.value(i));
    xlabel_w = std::max(xlabel_w, Canvas::text_width(xlabels[i]));
  }
  for (int j = 0; j < m.rows; ++j) {
    ylabels[j] = axis_value_text(ya, ay.value(j));
    ylabel_w = std::max(ylabel_w, Canvas::text_width(ylabels[j]));
  }
  const std::string xtitle = axis_heading(xa), ytitle = axis_heading(ya);
  const int line = kTextHeight + 10;
  const int title_y = kMargin;
  const int ytitle_y = title_y + line + 8;
  m.grid_top = ytitle_y + line;
  m.grid_left = kMargin + ylabel_w + 10;
  const int grid_w = m.columns * m.cell_px, grid_h = m.rows * m.cell_px;
  const int grid_right = m.grid_left + grid_w, grid_bottom = m.grid_top + grid_h;
  const int xticks_y = grid_bottom + 8;
  const int xtitle_y = xticks_y + line;
  // Right of the grid, clear of the last x tick value and of the x axis title
  // (both may reach past the grid's right edge on a narrow grid).
  const int legend_x = std::max({grid_right + 28, grid_right + xlabel_w / 2 + 16,
                                 m.grid_left + grid_w / 2 + Canvas::text_width(xtitle) / 2 + 16});
  const int swatch_w = 48, swatch_h = 16, entry_h = 26;
  // The gradient is wider than a swatch, to carry its scale; its label
  // goes above it, the scale's values below.
  const int gradient_w = 160;
  int legend_w = std::max(Canvas::text_width(slice_count), gradient_w + 8);
  for (const LegendEntry& e : legend)
    legend_w = std::max(legend_w, e.kind == 0 ? Canvas::text_width(e.label)
                                              : swatch_w + 10 + Canvas::text_width(e.label));
  // One row per entry, the scale's values one more, the slice count one more.
  const int legend_h = entry_h * static_cast<int>(legend.size() + 2);

  m.width = std::max({legend_x + legend_w + kMargin, kMargin * 2 + Canvas::text_width(title),
                      grid_right + Canvas::text_width(xtitle) / 2 + kMargin,
                      grid_right + xlabel_w / 2 + kMargin,
                      kMargin * 2 + Canvas::text_width(ytitle)});
  m.height = std::max(xtitle_y + kTextHeight + kMargin, m.grid_top + legend_h + kMargin);
  Canvas cv(m.width, m.height);

  cv.text(kMargin, title_y, title, kBlack);
  cv.text(kMargin, ytitle_y, ytitle, kText);

  // Cells, with a 1-pixel gap on the right and bottom of each as grid lines.
  cv.fill(m.grid_left - 1, m.grid_top - 1, grid_right, grid_bottom, kGridGap);
  for (int i = 0; i < m.columns; ++i)
    for (int j = 0; j < m.rows; ++j) {
      const int x0 = m.grid_left + i * m.cell_px;
      const int y0 = m.grid_top + (m.rows - 1 - j) * m.cell_px;
      cv.fill(x0, y0, x0 + m.cell_px - 1, y0 + m.cell_px - 1, cell_color(sample_at(i, j), view));
    }
  {
    const int x0 = m.grid_left + neutral[xa] * m.cell_px;
    const int y0 = m.grid_top + (m.rows - 1 - neutral[ya]) * m.cell_px;
    cv.frame(x0, y0, x0 + m.cell_px - 1, y0 + m.cell_px - 1, 2, kBlack);
    cv.frame(x0 + 2, y0 + 2, x0 + m.cell_px - 3, y0 + m.cell_px - 3, 1, kWhite);
  }

  // Ticks and their values.
  for (int i : tick_indices(m.columns, neutral[xa], m.cell_px, xlabel_w + 8)) {
    const int cx = m.cell_center_x(i);
    cv.fill(cx - 1, grid_bottom, cx + 1, grid_bottom + 5, kText);
    cv.text(cx - Canvas::text_width(xlabels[i]) / 2, xticks_y, xlabels[i], kText);
  }
  for (int j : tick_indices(m.rows, neutral[ya], m.cell_px, kTextHeight + 6)) {
    const int cy = m.cell_center_y(j);
    cv.fill(m.grid_left - 6, cy - 1, m.grid_left - 1, cy + 1, kText);
    cv.text(m.grid_left - 8 - Canvas::text_width(ylabels[j]), cy - kTextHeight / 2, ylabels[j],
            kText);
  }
  cv.text(m.grid_left + grid_w / 2 - Canvas::text_width(xtitle) / 2, xtitle_y, xtitle, kText);

  // Legend.
  int ly = m.grid_top;
  for (const LegendEntry& e : legend) {
    const int sy = ly + (kTextHeight - swatch_h) / 2;
    if (e.kind == 0) {
      // The gradient's title; the gradient and its scale take the next row.
      cv.text(legend_x, ly, e.label, kText);
    } else if (e.kind == 3) {
      for (int x = 0; x < gradient_w; ++x)
        cv.fill(legend_x + x, sy, legend_x + x + 1, sy + swatch_h,
                lerp(kQualityLow, kQualityHigh, static_cast<float>(x) / (gradient_w - 1)));
      // A tick every 0.1 under it, the ends and the middle labelled.
      const int tick_top = sy + swatch_h + 1;
      for (int k = 0; k <= 10; ++k) {
        const int x = legend_x + (k * (gradient_w - 1) + 5) / 10;
        cv.fill(x, tick_top, x + 1, tick_top + (k % 5 == 0 ? 6 : 3), kText);
      }
      for (const float v : {0.0f, 0.5f, 1.0f}) {
        const std::string label = v == 0.5f ? "0.5" : (v == 0.0f ? "0" : "1");
        const int x = legend_x + static_cast<int>(std::lround(v * (gradient_w - 1)));
        cv.text(x - Canvas::text_width(label) / 2, tick_top + 9, label, kText);
      }
      ly += entry_h;  // the scale's values
    } else if (e.kind == 1) {
      cv.fill(legend_x, sy, legend_x + swatch_w, sy + swatch_h, e.color);
      cv.text(legend_x + swatch_w + 10, ly, e.label, kText);
    } else {
      cv.fill(legend_x + swatch_w / 2 - swatch_h / 2, sy, legend_x + swatch_w / 2 + swatch_h / 2,
              sy + swatch_h, kGridGap);
      cv.frame(legend_x + swatch_w / 2 - swatch_h / 2, sy, legend_x + swatch_w / 2 + swatch_h / 2,
               sy + swatch_h, 2, kBlack);
      cv.text(legend_x + swatch_w + 10, ly, e.label, kText);
    }
    ly += entry_h;
  }
  cv.text(legend_x, ly, slice_count, kText);

  m.rgb = cv.release();
  return m;
}

// (x axis, y axis): the slices an animator asks about first.
constexpr int kSlices[4][2] = {{0, 1}, {1, 2}, {0, 2}, {1, 3}};

}  // namespace

std::vector<std::string> quality_map_names() {
  std::vector<std::string> names;
  for (const auto& s : kSlices) names.push_back(map_name(s[0], s[1], kQualityView));
  for (int t = 0; t < kQualityTermCount; ++t)
    names.push_back(map_name(kSlices[0][0], kSlices[0][1], t));
  return names;
}

Result<std::vector<uint8_t>> encode_map_png(const MapImage& map) {
  return raster::encode_png(map.width, map.height, map.rgb, "quality maps", map.name);
}

std::vector<MapImage> render_quality_maps(const ParamBox& box,
                                          std::span<const QualitySample> samples) {
  if (!check_quality_grid(box, samples).ok()) return {};
  int neutral[kParamAxisCount];
  for (int a = 0; a < kParamAxisCount; ++a)
    neutral[a] = neutral_index(axis_of(box, a), kNeutralValue[a]);
  std::vector<MapImage> maps;
  for (const auto& s : kSlices)
    maps.push_back(render_slice(box, samples, s[0], s[1], neutral, kQualityView));
  // One map per term on the first (neutral) slice: which edge each region
  // is near.
  for (int t = 0; t < kQualityTermCount; ++t)
    maps.push_back(render_slice(box, samples, kSlices[0][0], kSlices[0][1], neutral, t));
  return maps;
}

Status write_quality_maps(const ParamBox& box, std::span<const QualitySample> samples,
                          const std::string& directory, std::vector<std::string>* written) {
  GAIT_RETURN_IF_ERROR(check_quality_grid(box, samples));
  GAIT_RETURN_IF_ERROR(raster::ensure_directory(directory, "quality maps"));
  const std::filesystem::path dir(directory);
  for (const MapImage& m : render_quality_maps(box, samples)) {
    const std::string path = (dir / (m.name + ".png")).string();
    GAIT_RETURN_IF_ERROR(raster::write_png(path, m.width, m.height, m.rgb, "quality maps", m.name));
    if (written) written->push_back(path);
  }
  return Status::Ok();
}

}  // namespace gait
