// Coverage statistics and quality maps on a synthetic bake with a known
// validity pattern.
#include "gait/offline/quality_report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "test_support.h"

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

namespace gait {
namespace {

constexpr float kCycleSeconds = 1.2f;  // of the synthetic source cycle

// turn: -1.5 -1 -0.5 0 0.5 1 1.5; stride: 0.5 1 1.5 2 2.5; facing: -1 0 1;
// cadence: 0.8 1 1.2.
ParamBox small_box() {
  ParamBox b;
  b.turn = {-1.5f, 1.5f, 7};
  b.stride = {0.5f, 2.5f, 5};
  b.facing = {-1.0f, 1.0f, 3};
  b.cadence = {0.8f, 1.2f, 3};
  return b;
}

// Known pattern: IK when stride >= 2; else continuity when |turn| >= 1;
// else collision when facing > 0.5; else valid.
DiscardReason reason_for(const DeformParams& p) {
  if (p.stride >= 2.0f - 1e-4f) return DiscardReason::kIk;
  if (std::abs(p.turn) >= 1.0f - 1e-4f) return DiscardReason::kContinuity;
  if (p.facing > 0.5f) return DiscardReason::kCollision;
  return DiscardReason::kNone;
}

QualitySample make_sample(float turn, float stride, float facing, float cadence) {
  QualitySample s;
  s.params = {turn, stride, facing, cadence};
  s.outcome.speed_along = stride * 1.2f * cadence;
  s.outcome.turn_rate = turn * cadence / kCycleSeconds;
  s.outcome.facing_offset = facing;
  s.reason = reason_for(s.params);
  // Quality falls with stride so shading can be checked: 0.9 at 0.5, 0.3 at 1.5.
  s.quality = s.valid() ? 1.2f - 0.6f * stride : 0.0f;
  // The terms, for the term maps: reach falls with stride (to 0 at 2.5, the
  // IK cells included), timing with cadence away from 1, the other two are
  // high.
  s.terms.reach = std::clamp(1.2f - 0.6f * stride, 0.0f, 1.0f);
  s.terms.continuity = std::abs(turn) >= 1.0f - 1e-4f ? 0.0f : 1.0f;
  s.terms.clearance = facing > 0.5f ? 0.0f : 1.0f;
  s.terms.timing = 1.0f - std::abs(cadence - 1.0f);
  return s;
}

std::vector<QualitySample> grid_samples(const ParamBox& b) {
  std::vector<QualitySample> out(b.grid_count());
  for (int it = 0; it < b.turn.count; ++it)
    for (int is = 0; is < b.stride.count; ++is)
      for (int ifc = 0; ifc < b.facing.count; ++ifc)
        for (int ic = 0; ic < b.cadence.count; ++ic)
          out[b.grid_index(it, is, ifc, ic)] =
              make_sample(b.turn.value(it), b.stride.value(is), b.facing.value(ifc),
                          b.cadence.value(ic));
  return out;
}

struct Pixel {
  int r, g, b;
};
Pixel pixel(const MapImage& m, int x, int y) {
  const uint8_t* p = &m.rgb[(static_cast<size_t>(y) * m.width + x) * 3];
  return {p[0], p[1], p[2]};
}
Pixel cell_pixel(const MapImage& m, int i, int j) {
  return pixel(m, m.cell_center_x(i), m.cell_center_y(j));
}
const MapImage* find_map(const std::vector<MapImage>& maps, const std::string& name) {
  for (const MapImage& m : maps)
    if (m.name == name) return &m;
  return nullptr;
}

TEST(QualityReportCoverage, CountsAndDiscardsByReason) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const Coverage c = compute_coverage(b, samples, kCycleSeconds, 1.2f);
  ASSERT_EQ(b.grid_count(), 315);
  EXPECT_EQ(c.samples, 315);
  EXPECT_EQ(c.grid_samples, 315);
  // valid: 3 turns (|t| < 1) x 3 strides (< 2) x 2 facings (<= 0) x 3 cadences.
  EXPECT_EQ(c.valid, 54);
  EXPECT_FLOAT_EQ(c.valid_fraction, 54.0f / 315.0f);
  EXPECT_FLOAT_EQ(c.grid_valid_fraction, 54.0f / 315.0f);
  EXPECT_EQ(c.discarded[static_cast<int>(DiscardReason::kNone)], 54);
  EXPECT_EQ(c.discarded[static_cast<int>(DiscardReason::kIk)], 2 * 7 * 3 * 3);
  EXPECT_EQ(c.discarded[static_cast<int>(DiscardReason::kContinuity)], 3 * 4 * 3 * 3);
  EXPECT_EQ(c.discarded[static_cast<int>(DiscardReason::kCollision)], 3 * 3 * 1 * 3);
}

TEST(QualityReportCoverage, PerAxisFractions) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const Coverage c = compute_coverage(b, samples, kCycleSeconds, 1.2f);
  const AxisCoverage& turn = c.per_axis[0];
  EXPECT_EQ(turn.axis, "turn");
  ASSERT_EQ(turn.values.size(), 7u);
  ASSERT_EQ(turn.valid_fraction.size(), 7u);
  // At a valid turn: 3 strides x 2 facings x 3 cadences of 5 x 3 x 3.
  const float expected_turn[7] = {0, 0, 18.0f / 45, 18.0f / 45, 18.0f / 45, 0, 0};
  for (int i = 0; i < 7; ++i) {
    EXPECT_FLOAT_EQ(turn.values[i], b.turn.value(i));
    EXPECT_FLOAT_EQ(turn.valid_fraction[i], expected_turn[i]) << "turn index " << i;
  }
  const AxisCoverage& stride = c.per_axis[1];
  EXPECT_EQ(stride.axis, "stride");
  ASSERT_EQ(stride.valid_fraction.size(), 5u);
  const float expected_stride[5] = {18.0f / 63, 18.0f / 63, 18.0f / 63, 0, 0};
  for (int i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(stride.valid_fraction[i], expected_stride[i]);
  const AxisCoverage& facing = c.per_axis[2];
  EXPECT_EQ(facing.axis, "facing");
  ASSERT_EQ(facing.valid_fraction.size(), 3u);
  EXPECT_FLOAT_EQ(facing.valid_fraction[0], 27.0f / 105);
  EXPECT_FLOAT_EQ(facing.valid_fraction[1], 27.0f / 105);
  EXPECT_FLOAT_EQ(facing.valid_fraction[2], 0.0f);
  const AxisCoverage& cadence = c.per_axis[3];
  EXPECT_EQ(cadence.axis, "cadence");
  ASSERT_EQ(cadence.valid_fraction.size(), 3u);
  for (float f : cadence.valid_fraction) EXPECT_FLOAT_EQ(f, 18.0f / 105);
}

TEST(QualityReportCoverage, SpeedRanges) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const Coverage c = compute_coverage(b, samples, kCycleSeconds, 1.2f);
  // Straight walking: strides 0.5..1.5, cadences 0.8..1.2, speed = s * 1.2 * c.
  ASSERT_TRUE(c.neutral_speed.any);
  EXPECT_NEAR(c.neutral_speed.min_mps, 0.5f * 1.2f * 0.8f, 1e-5f);
  EXPECT_NEAR(c.neutral_speed.max_mps, 1.5f * 1.2f * 1.2f, 1e-5f);
  EXPECT_NEAR(c.neutral_speed.key, 0.0f, 1e-6f);

  ASSERT_EQ(c.speed_by_turn_rate.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    const SpeedRange& r = c.speed_by_turn_rate[i];
    // Key: the turn rate at cadence 1 (the neutral cadence).
    EXPECT_NEAR(r.key, b.turn.value(i) / kCycleSeconds, 1e-5f) << i;
    const bool expect_any = std::abs(b.turn.value(i)) < 0.9f;
    EXPECT_EQ(r.any, expect_any) << "turn index " << i;
    if (expect_any) {
      EXPECT_NEAR(r.min_mps, 0.48f, 1e-5f);
      EXPECT_NEAR(r.max_mps, 2.16f, 1e-5f);
    }
  }
  ASSERT_EQ(c.speed_by_facing.size(), 3u);
  EXPECT_NEAR(c.speed_by_facing[0].key, -1.0f, 1e-6f);
  EXPECT_NEAR(c.speed_by_facing[2].key, 1.0f, 1e-6f);
  EXPECT_TRUE(c.speed_by_facing[0].any);
  EXPECT_TRUE(c.speed_by_facing[1].any);
  EXPECT_FALSE(c.speed_by_facing[2].any);  // collision at facing 1
  EXPECT_NEAR(c.speed_by_facing[0].max_mps, 2.16f, 1e-5f);
}

TEST(QualityReportCoverage, RefinementSamplesWidenSpeedButNotGridFractions) {
  const ParamBox b = small_box();
  auto samples = grid_samples(b);
  const Coverage before = compute_coverage(b, samples, kCycleSeconds, 1.2f);
  // A valid refinement sample between strides 1.5 and 2 on the straight line,
  // and one off the turn grid, turning faster than the straight-walk
  // tolerance (0.3 rad/s against 0.25), that must not enter any speed table.
  samples.push_back(make_sample(0.0f, 1.8f, 0.0f, 1.2f));
  samples.push_back(make_sample(0.3f, 1.9f, 0.0f, 1.2f));
  const Coverage c = compute_coverage(b, samples, kCycleSeconds, 1.2f);
  EXPECT_EQ(c.samples, 317);
  EXPECT_EQ(c.valid, 56);
  EXPECT_EQ(c.grid_samples, 315);
  EXPECT_FLOAT_EQ(c.grid_valid_fraction, before.grid_valid_fraction);
  EXPECT_FLOAT_EQ(c.valid_fraction, 56.0f / 317.0f);
  for (int a = 0; a < kParamAxisCount; ++a)
    EXPECT_EQ(c.per_axis[a].valid_fraction, before.per_axis[a].valid_fraction) << a;
  EXPECT_NEAR(c.neutral_speed.max_mps, 1.8f * 1.2f * 1.2f, 1e-5f);
  EXPECT_NEAR(c.speed_by_turn_rate[4].max_mps, 2.16f, 1e-5f);  // turn 0.5: unchanged
  EXPECT_NEAR(c.speed_by_facing[1].max_mps, 1.8f * 1.2f * 1.2f, 1e-5f);
  // One that turns within the tolerance counts as straight walking.
  samples.push_back(make_sample(0.1f, 1.95f, 0.0f, 1.2f));
  const Coverage d = compute_coverage(b, samples, kCycleSeconds, 1.2f);
  EXPECT_NEAR(d.neutral_speed.max_mps, 1.95f * 1.2f * 1.2f, 1e-5f);
}

TEST(QualityReportCoverage, EmptySamplesGiveZeroCounts) {
  const Coverage c = compute_coverage(small_box(), {}, kCycleSeconds, 1.2f);
  EXPECT_EQ(c.samples, 0);
  EXPECT_EQ(c.valid, 0);
  EXPECT_EQ(c.valid_fraction, 0.0f);
  EXPECT_EQ(c.grid_samples, 0);
  for (int r = 0; r < kDiscardReasonCount; ++r) EXPECT_EQ(c.discarded[r], 0);
  EXPECT_EQ(c.per_axis[0].axis, "turn");
  EXPECT_TRUE(c.per_axis[0].values.empty());
  EXPECT_TRUE(c.speed_by_turn_rate.empty());
  EXPECT_TRUE(c.speed_by_facing.empty());
  EXPECT_FALSE(c.neutral_speed.any);
  // The reports of an empty coverage still render.
  EXPECT_NE(coverage_table_markdown(c).find("| samples | 0"), std::string::npos);
  EXPECT_EQ(coverage_json(c)["samples"], 0);
}

TEST(QualityReportCoverage, FewerSamplesThanGridCountsWhatIsThere) {
  const ParamBox b = small_box();
  auto samples = grid_samples(b);
  samples.resize(100);
  const Coverage c = compute_coverage(b, samples, kCycleSeconds, 1.2f);
  EXPECT_EQ(c.samples, 100);
  int valid = 0;
  for (const QualitySample& s : samples) valid += s.valid();
  EXPECT_EQ(c.valid, valid);
  EXPECT_EQ(c.grid_samples, 0);
  EXPECT_TRUE(c.per_axis[1].valid_fraction.empty());
  EXPECT_TRUE(c.speed_by_turn_rate.empty());
}

TEST(QualityReportCoverage, MarkdownAndJson) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const Coverage c = compute_coverage(b, samples, kCycleSeconds, 1.2f);
  const std::string md = coverage_table_markdown(c);
  EXPECT_NE(md.find("| valid | 54 (17.1 %) |"), std::string::npos) << md;
  EXPECT_NE(md.find("0.48 – 2.16"), std::string::npos) << md;
  // Turn -1.5 rad = -86 deg: no valid speed; turn 0.5 rad = 29 deg: valid.
  EXPECT_NE(md.find("| -86 | -71.6 | none |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 29 | 23.9 | 0.48 – 2.16 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2.5 | 0.0 % |"), std::string::npos) << md;

  const nlohmann::json j = coverage_json(c);
  EXPECT_EQ(j["samples"], 315);
  EXPECT_EQ(j["valid"], 54);
  EXPECT_EQ(j["discarded"]["ik"], 126);
  EXPECT_EQ(j["discarded"]["continuity"], 108);
  EXPECT_EQ(j["discarded"]["collision"], 27);
  ASSERT_EQ(j["per_axis"]["stride"]["valid_fraction"].size(), 5u);
  EXPECT_NEAR(j["per_axis"]["turn"]["valid_fraction"][3].get<float>(), 0.4f, 1e-6f);
  ASSERT_EQ(j["speed_by_turn_rate"].size(), 7u);
  EXPECT_FALSE(j["speed_by_turn_rate"][0]["any"].get<bool>());
  EXPECT_TRUE(j["speed_by_turn_rate"][0]["min_mps"].is_null());
  EXPECT_NEAR(j["speed_by_turn_rate"][3]["max_mps"].get<float>(), 2.16f, 1e-5f);
  EXPECT_NEAR(j["neutral_speed"]["min_mps"].get<float>(), 0.48f, 1e-5f);
}

TEST(QualityReportCoverage, TheCurveFallsWithTheMinimumQuality) {
  // Valid samples have quality 0.9 (stride 0.5), 0.6 (stride 1) and 0.3
  // (stride 1.5), 18 of each among the 315 grid samples.
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const Coverage c = compute_coverage(b, samples, kCycleSeconds, 1.2f);
  ASSERT_EQ(c.by_quality.size(), std::size(kCoverageQualities));
  const QualityCoverage& half = c.by_quality[0];
  const QualityCoverage& most = c.by_quality[1];
  EXPECT_EQ(half.min_quality, 0.5f);
  EXPECT_EQ(half.samples, 36);
  EXPECT_FLOAT_EQ(half.valid_fraction, 36.0f / 315.0f);
  EXPECT_EQ(most.min_quality, 0.7f);
  EXPECT_EQ(most.samples, 18);
  EXPECT_EQ(c.by_quality[2].samples, 18);  // 0.8
  EXPECT_EQ(c.by_quality[4].samples, 0);   // 0.95
  EXPECT_FALSE(c.by_quality[4].speed.any);
  // Straight walking: strides 0.5 and 1 at 0.5, only 0.5 at 0.7, so the
  // fastest walk is slower.
  ASSERT_TRUE(half.speed.any && most.speed.any);
  EXPECT_LT(most.speed.max_mps, half.speed.max_mps);
  for (size_t i = 1; i < c.by_quality.size(); ++i)
    EXPECT_LE(c.by_quality[i].valid_fraction, c.by_quality[i - 1].valid_fraction) << i;

  const nlohmann::json j = coverage_json(c);
  ASSERT_EQ(j["by_quality"].size(), std::size(kCoverageQualities));
  EXPECT_NEAR(j["by_quality"][0]["min_quality"].get<float>(), 0.5f, 1e-6f);
  EXPECT_NEAR(j["by_quality"][0]["valid_fraction"].get<float>(), 36.0f / 315.0f, 1e-6f);
  ASSERT_EQ(j["by_quality"][1]["speed_range_mps"].size(), 2u);
  EXPECT_TRUE(j["by_quality"][4]["speed_range_mps"].empty());
  EXPECT_TRUE(j["terms"].contains("timing"));
  const std::string md = coverage_table_markdown(c);
  // 18 samples at 0.7, half of the 36 at 0.5.
  EXPECT_NE(md.find("| 0.70 | 5.7 % | 18 | 50.0 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.50 | 11.4 % | 36 | 100.0 % |"), std::string::npos) << md;
}

TEST(QualityReportMaps, FourSlicesAndFourTermMapsWithCellsWhereTheySay) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const std::vector<MapImage> maps = render_quality_maps(b, samples);
  ASSERT_EQ(maps.size(), 8u);
  const struct {
    const char* name;
    int columns, rows;
  } kExpected[] = {{"turn_x_stride", 7, 5},
                   {"stride_x_facing", 5, 3},
                   {"turn_x_facing", 7, 3},
                   {"stride_x_cadence", 5, 3},
                   {"reach_turn_x_stride", 7, 5},
                   {"continuity_turn_x_stride", 7, 5},
                   {"clearance_turn_x_stride", 7, 5},
                   {"timing_turn_x_stride", 7, 5}};
  ASSERT_EQ(quality_map_names().size(), maps.size());
  for (size_t k = 0; k < maps.size(); ++k) EXPECT_EQ(quality_map_names()[k], maps[k].name);
  for (const auto& e : kExpected) {
    const MapImage* m = find_map(maps, e.name);
    ASSERT_NE(m, nullptr) << e.name;
    EXPECT_EQ(m->columns, e.columns) << e.name;
    EXPECT_EQ(m->rows, e.rows) << e.name;
    EXPECT_GE(m->cell_px, 16);
    EXPECT_LE(m->cell_px, 24);
    EXPECT_EQ(m->rgb.size(), static_cast<size_t>(m->width) * m->height * 3) << e.name;
    // The cell block, the labels and the legend all fit.
    EXPECT_GT(m->grid_left, 0);
    EXPECT_GT(m->grid_top, 0);
    EXPECT_LT(m->grid_left + m->columns * m->cell_px, m->width);
    EXPECT_LT(m->grid_top + m->rows * m->cell_px, m->height);
  }
}

TEST(QualityReportMaps, TermMapsShadeEveryCellByItsTerm) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const std::vector<MapImage> maps = render_quality_maps(b, samples);
  const MapImage* reach = find_map(maps, "reach_turn_x_stride");
  const MapImage* continuity = find_map(maps, "continuity_turn_x_stride");
  ASSERT_NE(reach, nullptr);
  ASSERT_NE(continuity, nullptr);
  auto brightness = [](Pixel p) { return p.r + p.g + p.b; };
  // Reach falls with stride: darker at stride 0.5 (row 0) than at 1.5 (row
  // 2), and the IK cells of stride 2.5 (row 4) are shaded too, lightest,
  // not red as on the quality map.
  const Pixel r0 = cell_pixel(*reach, 3, 0), r2 = cell_pixel(*reach, 3, 2), r4 = cell_pixel(*reach, 3, 4);
  EXPECT_LT(brightness(r0), brightness(r2));
  EXPECT_LT(brightness(r2), brightness(r4));
  EXPECT_GT(r4.g, r4.r);  // the low end of the green ramp, not the IK red
  // Continuity: 1 where |turn| < 1, 0 at the continuity discards (column 6).
  const Pixel c_in = cell_pixel(*continuity, 3, 1), c_out = cell_pixel(*continuity, 6, 1);
  EXPECT_LT(brightness(c_in), brightness(c_out));
  EXPECT_GT(c_out.g, c_out.b);  // not the continuity magenta
}

TEST(QualityReportMaps, CellColoursFollowValidityAndReason) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const std::vector<MapImage> maps = render_quality_maps(b, samples);
  const MapImage* ts = find_map(maps, "turn_x_stride");  // at facing 0, cadence 1
  ASSERT_NE(ts, nullptr);
  // turn 0 (column 3), stride 0.5 (row 0): valid -> green.
  const Pixel valid = cell_pixel(*ts, 3, 0);
  EXPECT_GT(valid.g, valid.r + 40);
  EXPECT_GT(valid.g, valid.b + 40);
  // Higher quality is darker: stride 0.5 (q 0.9) against stride 1.5 (q 0.3).
  const Pixel light = cell_pixel(*ts, 3, 2);
  EXPECT_GT(light.g, light.r);  // still green
  EXPECT_LT(valid.r + valid.g + valid.b, light.r + light.g + light.b);
  // stride 2.5 (row 4): IK -> red.
  const Pixel ik = cell_pixel(*ts, 3, 4);
  EXPECT_GT(ik.r, ik.g + 80);
  EXPECT_GT(ik.r, ik.b + 80);
  // turn 1.5 (column 6), stride 1: continuity -> magenta (red and blue, no green).
  const Pixel cont = cell_pixel(*ts, 6, 1);
  EXPECT_GT(cont.r, cont.g + 60);
  EXPECT_GT(cont.b, cont.g + 60);

  const MapImage* tf = find_map(maps, "turn_x_facing");  // at stride 1, cadence 1
  ASSERT_NE(tf, nullptr);
  // turn 0, facing 1 (row 2): collision -> blue.
  const Pixel col = cell_pixel(*tf, 3, 2);
  EXPECT_GT(col.b, col.r + 80);
  EXPECT_GT(col.b, col.g + 40);
  const Pixel tf_valid = cell_pixel(*tf, 3, 1);
  EXPECT_GT(tf_valid.g, tf_valid.r + 40);
}

// Dark pixels (near black) inside the block of cell (i, j).
int dark_pixels_in_cell(const MapImage& m, int i, int j) {
  const int x0 = m.grid_left + i * m.cell_px;
  const int y0 = m.grid_top + (m.rows - 1 - j) * m.cell_px;
  int n = 0;
  for (int y = y0; y < y0 + m.cell_px; ++y)
    for (int x = x0; x < x0 + m.cell_px; ++x) {
      const Pixel p = pixel(m, x, y);
      n += p.r + p.g + p.b < 60;
    }
  return n;
}

TEST(QualityReportMaps, NeutralCellIsMarked) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const std::vector<MapImage> maps = render_quality_maps(b, samples);
  const MapImage* ts = find_map(maps, "turn_x_stride");
  ASSERT_NE(ts, nullptr);
  // Neutral: turn 0 (column 3), stride 1 (row 1). Its neighbours are valid too.
  EXPECT_GT(dark_pixels_in_cell(*ts, 3, 1), ts->cell_px * 4);
  EXPECT_EQ(dark_pixels_in_cell(*ts, 4, 1), 0);
  EXPECT_EQ(dark_pixels_in_cell(*ts, 3, 0), 0);
}

TEST(QualityReportMaps, MapsCarryText) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const std::vector<MapImage> maps = render_quality_maps(b, samples);
  ASSERT_FALSE(maps.empty());
  const MapImage& m = maps[0];
  // The title band above the grid holds dark text pixels; a map without text
  // would be white there.
  int dark = 0;
  for (int y = 0; y < m.grid_top - 2; ++y)
    for (int x = 0; x < m.width; ++x) {
      const Pixel p = pixel(m, x, y);
      dark += p.r + p.g + p.b < 200;
    }
  EXPECT_GT(dark, 200);
  // So does the legend to the right of the grid.
  dark = 0;
  for (int y = m.grid_top; y < m.height; ++y)
    for (int x = m.grid_left + m.columns * m.cell_px + 8; x < m.width; ++x) {
      const Pixel p = pixel(m, x, y);
      dark += p.r + p.g + p.b < 200;
    }
  EXPECT_GT(dark, 200);
}

TEST(QualityReportMaps, WritesPngFilesThatDecodeToTheMaps) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  const std::filesystem::path dir = test::temp_dir("quality_report") / "maps";
  std::filesystem::remove_all(dir);
  std::vector<std::string> written;
  const Status st = write_quality_maps(b, samples, dir.string(), &written);
  ASSERT_TRUE(st.ok()) << st.to_string();
  ASSERT_EQ(written.size(), 8u);
  const std::vector<MapImage> maps = render_quality_maps(b, samples);
  for (size_t k = 0; k < written.size(); ++k) {
    EXPECT_EQ(std::filesystem::path(written[k]).filename().string(), maps[k].name + ".png");
    std::ifstream f(written[k], std::ios::binary);
    ASSERT_TRUE(f) << written[k];
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)),
                                           std::istreambuf_iterator<char>());
    const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    ASSERT_GE(bytes.size(), 8u);
    EXPECT_TRUE(std::equal(kSignature, kSignature + 8, bytes.begin())) << written[k];
    int w = 0, h = 0, n = 0;
    unsigned char* px = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w,
                                              &h, &n, 3);
    ASSERT_NE(px, nullptr) << written[k];
    EXPECT_EQ(w, maps[k].width);
    EXPECT_EQ(h, maps[k].height);
    EXPECT_TRUE(std::equal(px, px + static_cast<size_t>(w) * h * 3, maps[k].rgb.begin()));
    stbi_image_free(px);
  }
}

TEST(QualityReportMaps, EmptySamplesAreAnError) {
  const std::filesystem::path dir = test::temp_dir("quality_report") / "empty";
  std::vector<std::string> written;
  const Status st = write_quality_maps(small_box(), {}, dir.string(), &written);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("got none"), std::string::npos) << st.message();
  EXPECT_TRUE(written.empty());
  EXPECT_TRUE(render_quality_maps(small_box(), {}).empty());
}

TEST(QualityReportMaps, FewerSamplesThanGridAreAnError) {
  const ParamBox b = small_box();
  auto samples = grid_samples(b);
  samples.resize(b.grid_count() - 1);
  const Status st =
      write_quality_maps(b, samples, (test::temp_dir("quality_report") / "short").string());
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("315"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("314"), std::string::npos) << st.message();
  EXPECT_TRUE(render_quality_maps(b, samples).empty());
}

TEST(QualityReportMaps, SamplesOfAnotherBoxAreAnError) {
  const ParamBox b = small_box();
  auto samples = grid_samples(b);
  samples[17].params.stride += 0.3f;
  const Status st = check_quality_grid(b, samples);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("sample 17"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("stride"), std::string::npos) << st.message();
  EXPECT_TRUE(render_quality_maps(b, samples).empty());
}

TEST(QualityReportMaps, EmptyAxisIsAnError) {
  ParamBox b = small_box();
  b.facing.count = 0;
  const Status st = check_quality_grid(b, grid_samples(small_box()));
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("facing.count"), std::string::npos) << st.message();
  // compute_coverage does not crash on it either.
  const Coverage c = compute_coverage(b, grid_samples(small_box()), kCycleSeconds, 1.2f);
  EXPECT_EQ(c.samples, 315);
  EXPECT_EQ(c.grid_samples, 0);
}

TEST(QualityReportMaps, UnwritableDirectoryIsAnIoError) {
  const ParamBox b = small_box();
  const auto samples = grid_samples(b);
  // A regular file where the directory should be.
  const std::filesystem::path file = test::temp_dir("quality_report") / "not_a_dir";
  std::ofstream(file) << "x";
  const Status st = write_quality_maps(b, samples, file.string());
  EXPECT_EQ(st.code(), StatusCode::kIoError);
  EXPECT_NE(st.message().find("not_a_dir"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace gait
