// The bake's limits: worker threads capped at 4 x the hardware threads, and
// one progress bar for the whole bake (grid and refinement, of the forward
// walk and the backward one).
#include <gtest/gtest.h>

#include <thread>
#include <utility>
#include <vector>

#include "gait/offline/bake.h"
#include "gait/offline/builtin_walker.h"
#include "gait/offline/import.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/leg_map_detect.h"

namespace gait {
namespace {

const Cycle& walker_cycle() {
  static const Cycle cycle = [] {
    const Character ch = builtin_character();
    return analyze_cycle(ch, *detect_leg_map(ch.skeleton))->cycle;
  }();
  return cycle;
}

BakeOptions small_box(int refine) {
  BakeOptions o;
  o.box.turn.count = 5;
  o.box.stride.count = 5;
  o.box.facing.count = 3;
  o.box.cadence.count = 2;
  o.box.refine_levels = refine;
  return o;
}

TEST(BakeLimits, ThreadsAreCappedAtFourPerHardwareThread) {
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_EQ(max_bake_threads(), 4 * hw);
  BakeOptions o = small_box(0);
  o.threads = max_bake_threads() + 1;
  Result<BakeResult> r = bake(walker_cycle(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kOutOfRange);
  EXPECT_NE(r.status().message().find("threads " + std::to_string(o.threads) + " is outside 0.." +
                                      std::to_string(4 * hw)),
            std::string::npos)
      << r.status().message();
  o.threads = -1;
  EXPECT_EQ(bake(walker_cycle(), o).status().code(), StatusCode::kOutOfRange);
  o.threads = max_bake_threads();
  Result<BakeResult> ok = bake(walker_cycle(), o);
  ASSERT_TRUE(ok.ok()) << ok.status().to_string();
  EXPECT_EQ(ok->stats.threads, max_bake_threads());
}

// Every (done, total) the bake reports.
std::vector<std::pair<int, int>> progress_of(BakeOptions o, BakeStats* stats) {
  std::vector<std::pair<int, int>> calls;
  o.progress = [&](int done, int total) { calls.emplace_back(done, total); };
  Result<BakeResult> r = bake(walker_cycle(), o);
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  if (r.ok()) *stats = r->stats;
  return calls;
}

TEST(BakeLimits, OneProgressBarReachesItsEndOnceAtTheEnd) {
  for (int refine : {0, 1, 3}) {
    BakeStats st;
    const auto calls = progress_of(small_box(refine), &st);
    ASSERT_FALSE(calls.empty());
    int ends = 0;
    for (size_t i = 0; i < calls.size(); ++i) {
      ends += calls[i].first >= calls[i].second;
      if (i > 0) {
        EXPECT_GE(calls[i].first, calls[i - 1].first) << "refine " << refine;
        EXPECT_GE(calls[i].second, calls[i - 1].second) << "refine " << refine;
      }
    }
    EXPECT_EQ(ends, 1) << "refine " << refine << ": the bar reached its end " << ends << " times";
    // The bar covers the backward walk's samples too.
    EXPECT_EQ(calls.back().first, st.samples + st.backward_samples);
    EXPECT_EQ(calls.back().second, st.samples + st.backward_samples);
    EXPECT_GT(st.backward_samples, 0);
    if (refine > 0) EXPECT_GT(st.refined_samples, 0);
  }
}

}  // namespace
}  // namespace gait
