// The concept figures on the built-in walker: names and sizes, the phase
// strips read back pixel by pixel, the deformation panels against the
// runtime's own path and locks, and the errors.
#include "gait/offline/figures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/runtime/motion_asset.h"
#include "test_support.h"

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

namespace gait {
namespace {

constexpr Side kSides[kSideCount] = {Side::kLeft, Side::kRight};

class FiguresTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Character ch = builtin_character();
    Result<LegMap> legs = detect_leg_map(ch.skeleton);
    ASSERT_TRUE(legs.ok()) << legs.status().to_string();
    Result<CycleAnalysis> a = analyze_cycle(ch, *legs);
    ASSERT_TRUE(a.ok()) << a.status().to_string();
    cycle_ = new Cycle(std::move(a->cycle));
    FigureOptions o;
    o.label = "builtin_walker (walk)";
    Result<Figures> f = render_figures(*cycle_, o);
    ASSERT_TRUE(f.ok()) << f.status().to_string();
    figures_ = new Figures(std::move(f).value());
  }
  static void TearDownTestSuite() {
    delete figures_;
    delete cycle_;
    figures_ = nullptr;
    cycle_ = nullptr;
  }
  static const Cycle& cycle() { return *cycle_; }
  static const Figures& figures() { return *figures_; }

  static Cycle* cycle_;
  static Figures* figures_;
};
Cycle* FiguresTest::cycle_ = nullptr;
Figures* FiguresTest::figures_ = nullptr;

void expect_inside(const FigureImage& im, const PhaseStripLayout& st) {
  EXPECT_GE(st.left, 0);
  EXPECT_GE(st.top, 0);
  EXPECT_GT(st.frame_px, 0);
  EXPECT_GT(st.height, 0);
  EXPECT_LE(st.left + st.frames * st.frame_px, im.width);
  EXPECT_LE(st.top + st.height, im.height);
}

// Every pixel of every frame's column (its edges and centre) has the colour
// of that frame's phase.
void expect_strip_matches(const FigureImage& im, const PhaseStripLayout& st, const Cycle& c,
                          Side side) {
  ASSERT_EQ(st.frames, c.frame_count);
  for (int i = 0; i < c.frame_count; ++i) {
    const FigureColor want = figure_phase_color(c.phase(side, i));
    const int x0 = st.left + i * st.frame_px, x1 = x0 + st.frame_px - 1;
    for (int x : {x0, st.column_center_x(i), x1})
      for (int y : {st.top, st.center_y(), st.top + st.height - 1}) {
        const FigureColor got = im.pixel(x, y);
        EXPECT_EQ(got, want) << im.name << " " << side_name(side) << " frame " << i << " ("
                             << foot_phase_name(c.phase(side, i)) << ") at pixel " << x << ","
                             << y << ": got " << int(got.r) << "," << int(got.g) << ","
                             << int(got.b);
      }
  }
}

TEST_F(FiguresTest, ImagesHaveTheirNamesAndSizes) {
  const std::vector<const FigureImage*> ims = figures().images();
  ASSERT_EQ(ims.size(), 3u);
  EXPECT_EQ(ims[0]->name, "phases");
  EXPECT_EQ(ims[1]->name, "deformations");
  EXPECT_EQ(ims[2]->name, "foot_repair");
  for (const FigureImage* im : ims) {
    EXPECT_GE(im->width, 600) << im->name;
    EXPECT_GE(im->height, 400) << im->name;
    EXPECT_EQ(im->rgb.size(), static_cast<size_t>(im->width) * im->height * 3) << im->name;
  }
  for (Side s : kSides) {
    expect_inside(figures().phases.image, figures().phases.strips[static_cast<int>(s)]);
    expect_inside(figures().foot_repair->image, figures().foot_repair->strips[static_cast<int>(s)]);
  }
  const DeformationFigure& d = figures().deformations;
  ASSERT_EQ(d.panels.size(), 4u);
  const std::vector<DeformParams> want = default_deformation_panels();
  for (size_t i = 0; i < d.panels.size(); ++i) {
    const DeformationPanel& p = d.panels[i];
    EXPECT_EQ(p.params.turn, want[i].turn);
    EXPECT_EQ(p.params.stride, want[i].stride);
    EXPECT_EQ(p.params.facing, want[i].facing);
    EXPECT_GE(p.plot_left, 0);
    EXPECT_GE(p.plot_top, 0);
    EXPECT_LE(p.plot_left + p.plot_width, d.image.width);
    EXPECT_LE(p.plot_top + p.plot_height, d.image.height);
    // Two cycles, 4 samples a frame, and every point of the path and every
    // footprint inside the plot.
    EXPECT_EQ(p.path.size(), static_cast<size_t>(8 * cycle().frame_count + 1));
    auto inside = [&](Vec2 xz) {
      const Vec2 px = p.to_pixel(xz);
      return px.x >= p.plot_left && px.x <= p.plot_left + p.plot_width && px.y >= p.plot_top &&
             px.y <= p.plot_top + p.plot_height;
    };
    for (const Vec2& v : p.path) EXPECT_TRUE(inside(v)) << "panel " << i;
    for (const Footprint& f : p.footprints) EXPECT_TRUE(inside(f.ankle) && inside(f.toe));
  }
  // One scale for all panels, so they compare at a glance.
  for (const DeformationPanel& p : d.panels) EXPECT_EQ(p.px_per_m, d.panels[0].px_per_m);
}

TEST_F(FiguresTest, WrittenPngsDecodeToTheRenderedPixels) {
  const std::filesystem::path dir = test::temp_dir("figures") / "out";
  std::filesystem::remove_all(dir);
  FigureOptions o;
  o.label = "builtin_walker (walk)";
  std::vector<std::string> written;
  const Status st = write_figures(cycle(), o, dir.string(), &written);
  ASSERT_TRUE(st.ok()) << st.to_string();
  const std::vector<const FigureImage*> ims = figures().images();
  ASSERT_EQ(written.size(), ims.size());
  for (size_t i = 0; i < ims.size(); ++i) {
    EXPECT_EQ(std::filesystem::path(written[i]).filename().string(), ims[i]->name + ".png");
    int w = 0, h = 0, ch = 0;
    unsigned char* px = stbi_load(written[i].c_str(), &w, &h, &ch, 3);
    ASSERT_NE(px, nullptr) << written[i];
    EXPECT_EQ(w, ims[i]->width);
    EXPECT_EQ(h, ims[i]->height);
    if (w == ims[i]->width && h == ims[i]->height)
      EXPECT_TRUE(std::equal(px, px + static_cast<size_t>(w) * h * 3, ims[i]->rgb.begin()))
          << written[i] << " differs from the rendered image";
    stbi_image_free(px);
  }
}

TEST_F(FiguresTest, PhaseStripsShowTheCyclePhaseOfEachFrame) {
  // The four colours differ, and the walker has every phase in each foot, so
  // a strip drawn from the wrong foot or shifted by a frame shows here.
  std::set<std::tuple<int, int, int>> colours;
  for (int p = 0; p < kFootPhaseCount; ++p) {
    const FigureColor c = figure_phase_color(static_cast<FootPhase>(p));
    colours.insert({c.r, c.g, c.b});
  }
  EXPECT_EQ(colours.size(), 4u);
  for (Side s : kSides) {
    std::set<FootPhase> seen;
    for (int i = 0; i < cycle().frame_count; ++i) seen.insert(cycle().phase(s, i));
    EXPECT_EQ(seen.size(), 4u) << side_name(s);
    EXPECT_NE(cycle().phase(s, 0), cycle().phase(s, cycle().frame_count / 2)) << side_name(s);
  }
  for (Side s : kSides) {
    expect_strip_matches(figures().phases.image, figures().phases.strips[static_cast<int>(s)],
                         cycle(), s);
    expect_strip_matches(figures().foot_repair->image,
                         figures().foot_repair->strips[static_cast<int>(s)], cycle(), s);
  }
  // The two feet are drawn apart (their phases differ at frame 0).
  EXPECT_NE(figures().phases.strips[0].top, figures().phases.strips[1].top);
}

TEST_F(FiguresTest, TurnedPathEndsElsewhereThanTheNeutralOne) {
  const DeformationFigure& d = figures().deformations;
  ASSERT_EQ(d.panels.size(), 4u);
  const DeformationPanel& neutral = d.panels[0];
  const DeformationPanel& turned = d.panels[1];
  const DeformationPanel& shorter = d.panels[2];
  const DeformationPanel& faced = d.panels[3];
  const Vec2 n_end = neutral.path.back(), t_end = turned.path.back();
  // Neutral: two strides along +Z. Turned by +90 deg a cycle: half a circle
  // to the left (+X), ending behind the start's side, heading -Z.
  EXPECT_NEAR(glm::length(n_end), 2.0f * cycle().cycle_length(), 0.02f);
  EXPECT_GT(glm::length(n_end - t_end), 1.0f);
  EXPECT_GT(t_end.x, 1.0f);
  EXPECT_NEAR(glm::length(shorter.path.back()), 0.6f * glm::length(n_end), 0.02f);
  // Facing turns the body, not the path.
  EXPECT_NEAR(glm::length(faced.path.back() - n_end), 0.0f, 1e-3f);

  // Read back: each panel's end marker where its path ends; the neutral
  // panel is empty where the turned path ends.
  const FigureColor end = figure_path_end_color();
  for (const DeformationPanel* p : {&neutral, &turned, &shorter, &faced}) {
    const Vec2 px = p->to_pixel(p->path.back());
    EXPECT_EQ(d.image.pixel(static_cast<int>(px.x), static_cast<int>(px.y)), end);
  }
  const Vec2 elsewhere = neutral.to_pixel(t_end);
  EXPECT_NE(d.image.pixel(static_cast<int>(elsewhere.x), static_cast<int>(elsewhere.y)), end);
  const Vec2 there = turned.to_pixel(n_end);
  EXPECT_NE(d.image.pixel(static_cast<int>(there.x), static_cast<int>(there.y)), end);

  // The labels come from outcome_of().
  for (const DeformationPanel* p : {&neutral, &turned, &shorter, &faced}) {
    const Outcome o = outcome_of(cycle(), p->params);
    EXPECT_EQ(p->outcome.speed_along, o.speed_along);
    EXPECT_EQ(p->outcome.turn_rate, o.turn_rate);
  }
  EXPECT_GT(turned.outcome.turn_rate, 1.0f);
  EXPECT_LT(faced.outcome.speed_along, neutral.outcome.speed_along);
}

TEST_F(FiguresTest, FootprintsAreTheRuntimeLocks) {
  const DeformationFigure& d = figures().deformations;
  const int n = cycle().frame_count;
  Result<std::shared_ptr<const MotionAsset>> asset = MotionAsset::prepare(cycle(), {});
  ASSERT_TRUE(asset.ok()) << asset.status().to_string();
  for (const DeformationPanel& p : d.panels) {
    // Per foot one footprint a cycle (plus the one under way at frame 0),
    // one cycle apart, at its Supporting start; drawn in the foot's colour.
    for (Side s : kSides) {
      std::vector<const Footprint*> mine;
      for (const Footprint& f : p.footprints)
        if (f.side == s) mine.push_back(&f);
      ASSERT_GE(mine.size(), 2u) << side_name(s);
      for (const Footprint* f : mine) {
        const int frame = ((f->frame % n) + n) % n;
        EXPECT_EQ(frame, (*asset)->timeline(s).support_start) << side_name(s);
        const Vec2 px = p.to_pixel(f->ankle);
        EXPECT_EQ(d.image.pixel(static_cast<int>(px.x), static_cast<int>(px.y)),
                  figure_foot_color(s))
            << side_name(s) << " footprint at frame " << f->frame;
      }
      for (size_t i = 1; i < mine.size(); ++i) EXPECT_EQ(mine[i]->frame - mine[i - 1]->frame, n);
    }
    // The quality simulation locks the same places: compare distances
    // between locks (its world starts elsewhere, but distances agree).
    // The panel's verdict is the quality simulation's.
    QualityTrace trace;
    const QualitySample q = evaluate_quality(**asset, p.params, &trace);
    EXPECT_EQ(p.sample.reason, q.reason);
    EXPECT_EQ(p.sample.quality, q.quality);
    ASSERT_EQ(trace.frames.size(), static_cast<size_t>(2 * n));
    std::vector<std::pair<const Footprint*, Vec2>> pairs;
    for (const Footprint& f : p.footprints) {
      if (f.frame < 0) continue;
      const Vec3 lock = trace.frames[f.frame].lock[static_cast<int>(f.side)];
      pairs.push_back({&f, Vec2(lock.x, lock.z)});
    }
    ASSERT_GE(pairs.size(), 3u);
    for (size_t i = 1; i < pairs.size(); ++i)
      EXPECT_NEAR(glm::length(pairs[i].first->ankle - pairs[0].first->ankle),
                  glm::length(pairs[i].second - pairs[0].second), 1e-3f)
          << "turn " << p.params.turn << " stride " << p.params.stride << " facing "
          << p.params.facing;
  }
  // Facing +30 deg: the same path, but the feet turned with the body.
  const Footprint& a = d.panels[0].footprints[1];
  const Footprint& b = d.panels[3].footprints[1];
  const Vec2 da = a.toe - a.ankle, db = b.toe - b.ankle;
  const float turn = std::atan2(db.x, db.y) - std::atan2(da.x, da.y);
  EXPECT_NEAR(turn, kPi / 6.0f, 0.02f);
}

TEST_F(FiguresTest, FootRepairPlantsTheFoot) {
  const FootRepairFigure& f = *figures().foot_repair;
  EXPECT_EQ(f.params.turn, kPi / 3.0f);
  EXPECT_TRUE(f.sample.valid()) << discard_reason_name(f.sample.reason);
  EXPECT_LE(f.sample.planted_drift, 0.001f);
}

TEST_F(FiguresTest, UnwritableDirectoryIsAnIoError) {
  // A regular file where the directory should be.
  const std::filesystem::path file = test::temp_dir("figures") / "not_a_dir";
  std::ofstream(file) << "x";
  FigureOptions o;
  o.foot_repair = false;
  const Status st = write_figures(cycle(), o, file.string());
  EXPECT_EQ(st.code(), StatusCode::kIoError) << st.to_string();
  EXPECT_NE(st.message().find("not_a_dir"), std::string::npos) << st.message();
}

TEST_F(FiguresTest, UnwritableFileIsAnIoError) {
  const std::filesystem::path file = test::temp_dir("figures") / "not_a_dir2";
  std::ofstream(file) << "x";
  const std::string path = (file / "phases.png").string();
  const Status st = write_figure_png(figures().phases.image, path);
  EXPECT_EQ(st.code(), StatusCode::kIoError) << st.to_string();
  EXPECT_NE(st.message().find(path), std::string::npos) << st.message();
}

TEST_F(FiguresTest, EmptyDirectoryIsAnInvalidArgument) {
  FigureOptions o;
  o.foot_repair = false;
  const Status st = write_figures(cycle(), o, "");
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << st.to_string();
}

TEST_F(FiguresTest, BrokenCycleIsAnInvalidArgument) {
  Cycle bad = cycle();
  bad.phases[static_cast<int>(Side::kLeft)].pop_back();  // N - 1 phases
  const Result<PhaseFigure> p = render_phase_figure(bad, "bad");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(p.status().message().find("phases"), std::string::npos) << p.status().message();
  const Result<DeformationFigure> d = render_deformation_figure(bad, "bad");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument);
  const Result<FootRepairFigure> r = render_foot_repair_figure(bad, "bad", {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  const Status w = write_figures(bad, {}, (test::temp_dir("figures") / "bad").string());
  EXPECT_EQ(w.code(), StatusCode::kInvalidArgument);
}

TEST_F(FiguresTest, EmptyCycleIsAnInvalidArgument) {
  const Result<PhaseFigure> p = render_phase_figure(Cycle{}, "empty");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
}

TEST_F(FiguresTest, BadParametersAreInvalidArguments) {
  const DeformParams bad[] = {
      {std::nanf(""), 1.0f, 0.0f, 1.0f},
      {0.0f, -0.5f, 0.0f, 1.0f},
      {0.0f, 1.0f, 0.0f, 0.0f},
      {0.0f, 1.0f, INFINITY, 1.0f},
  };
  for (const DeformParams& p : bad) {
    const Result<DeformationFigure> d = render_deformation_figure(cycle(), "x", {&p, 1});
    ASSERT_FALSE(d.ok());
    EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(d.status().message().find("stride >= 0"), std::string::npos);
    const Result<FootRepairFigure> r = render_foot_repair_figure(cycle(), "x", p);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  }
}

TEST_F(FiguresTest, TooManyPanelsIsAnInvalidArgument) {
  const std::vector<DeformParams> nine(9);
  const Result<DeformationFigure> d = render_deformation_figure(cycle(), "x", nine);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(d.status().message().find("got 9"), std::string::npos) << d.status().message();
  // Eight are fine, in two columns.
  const std::vector<DeformParams> eight(8);
  const Result<DeformationFigure> ok = render_deformation_figure(cycle(), "x", eight);
  ASSERT_TRUE(ok.ok()) << ok.status().to_string();
  EXPECT_EQ(ok->panels.size(), 8u);
}

}  // namespace
}  // namespace gait
