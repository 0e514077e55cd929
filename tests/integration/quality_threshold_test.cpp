// The graded quality on a walk outside the suite's clips: the threshold
// still selects (the samples at 0.9 or more are 20-80 % of those at 0.5 or
// more) on a built-in walker with longer steps and a faster cadence than
// the default one, baked over the default box.
#include <gtest/gtest.h>

#include <cstdio>

#include "gait/offline/bake.h"
#include "gait/offline/builtin_walker.h"
#include "gait/offline/quality_report.h"
#include "walker_fixture.h"

namespace gait {
namespace {

TEST(QualityThreshold, SelectsOnAWalkOutsideTheSuite) {
  WalkerOptions o;
  o.frames = 30;  // 1.0 s cycles instead of 1.23 s
  o.stride_scale = 1.2f;
  Result<CycleAnalysis> a = test::analysis_of(make_builtin_walker(o));
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  Result<BakeResult> b = bake(a->cycle, BakeOptions{});
  ASSERT_TRUE(b.ok()) << b.status().to_string();
  const Coverage c = compute_coverage(*b->asset);
  ASSERT_GE(c.by_quality.size(), 4u);
  ASSERT_FLOAT_EQ(c.by_quality[3].min_quality, 0.9f);
  ASSERT_GT(c.by_quality[0].samples, 0);
  const float share =
      static_cast<float>(c.by_quality[3].samples) / static_cast<float>(c.by_quality[0].samples);
  EXPECT_GE(share, 0.2f);
  EXPECT_LE(share, 0.8f);
  // Each step of the curve keeps fewer samples and no wider a speed range.
  for (size_t i = 1; i < c.by_quality.size(); ++i) {
    EXPECT_LE(c.by_quality[i].samples, c.by_quality[i - 1].samples) << i;
    if (c.by_quality[i].speed.any) {
      EXPECT_GE(c.by_quality[i].speed.min_mps, c.by_quality[i - 1].speed.min_mps) << i;
      EXPECT_LE(c.by_quality[i].speed.max_mps, c.by_quality[i - 1].speed.max_mps) << i;
    }
  }
  std::printf("[ measure ] walker, 30 frames, stride x1.2: %d valid, %d at >= 0.5, %d at >= 0.9 "
              "(%.0f %%)\n",
              c.valid, c.by_quality[0].samples, c.by_quality[3].samples, 100.0f * share);
}

}  // namespace
}  // namespace gait
