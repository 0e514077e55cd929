// The envelope: its tolerances from the box, speed and turn-rate ranges over
// the qualifying samples, check_motion against the index, each error, and
// the one definition of the straight-walk speed range that the bake's
// coverage reports too.
#include "gait/runtime/envelope.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "gait/offline/quality_report.h"
#include "walker_fixture.h"

namespace gait {
namespace {

using test::small_walker_asset;

std::shared_ptr<const ParamIndex> index_of(std::shared_ptr<const MotionAsset> asset,
                                           float min_quality) {
  ParamIndexOptions io;
  io.min_quality = min_quality;
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(std::move(asset), io);
  return index.ok() ? *index : nullptr;
}

TEST(Envelope, TolerancesAreHalfAGridStepAtTheFastestCadence) {
  ParamBox box;
  box.turn = {-1.0f, 1.0f, 5};     // step 0.5 rad
  box.stride = {0.0f, 2.0f, 5};    // step 0.5
  box.facing = {-1.0f, 1.0f, 3};   // step 1 rad
  box.cadence = {0.5f, 1.5f, 3};   // fastest 1.5
  const ParamIndexOptions units;
  const EnvelopeTolerances t = envelope_tolerances(box, 1.25f, 1.2f, units);
  EXPECT_FLOAT_EQ(t.turn_rate, 0.5f * 0.5f * 1.5f / 1.25f);
  EXPECT_FLOAT_EQ(t.speed, 0.5f * 0.5f * 1.5f * 1.2f);
  EXPECT_FLOAT_EQ(t.facing, 0.25f);  // min(half the facing step, 0.25)
  const float ds = t.speed / units.speed_unit, dt = t.turn_rate / units.turn_rate_unit,
              df = 0.5f / units.facing_unit;
  EXPECT_FLOAT_EQ(t.motion, std::sqrt(2.0f * ds * ds + dt * dt + df * df));
  // A single-point box still has a floor.
  ParamBox point;
  point.turn = point.stride = point.facing = point.cadence = {1.0f, 1.0f, 1};
  const EnvelopeTolerances f = envelope_tolerances(point, 1.0f, 1.0f, units);
  EXPECT_FLOAT_EQ(f.turn_rate, 1e-3f);
  EXPECT_FLOAT_EQ(f.speed, 1e-3f);
  EXPECT_FLOAT_EQ(f.facing, 1e-3f);
}

TEST(Envelope, StraightWalkSpeedRangeIsTheBakeCoverages) {
  const auto asset = small_walker_asset();
  ASSERT_TRUE(asset);
  // min_quality 0: the index holds every valid sample, as the coverage counts.
  const auto index = index_of(asset, 0.0f);
  ASSERT_TRUE(index);
  const Envelope env(index);
  const Result<MotionRange> r = env.speed_range(0.0f);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const Coverage c = compute_coverage(*asset);
  ASSERT_TRUE(c.neutral_speed.any);
  EXPECT_EQ(c.neutral_speed.min_mps, r->min);
  EXPECT_EQ(c.neutral_speed.max_mps, r->max);
  EXPECT_LT(r->min, r->max);
}

TEST(Envelope, RangesComeFromTheQualifyingSamplesOnly) {
  const auto asset = small_walker_asset();
  ASSERT_TRUE(asset);
  const auto all = index_of(asset, 0.0f);
  ASSERT_TRUE(all);
  const Envelope env(all);
  const Result<MotionRange> speeds = env.speed_range(0.0f);
  ASSERT_TRUE(speeds.ok());
  // Every sample the range counted qualifies, faces the path and walks
  // straight; the extremes are some sample's ground speed.
  const EnvelopeTolerances& tol = env.tolerances();
  int counted = 0;
  bool min_seen = false, max_seen = false;
  for (const QualitySample& q : asset->samples()) {
    if (!q.valid() || std::abs(wrap_angle(q.outcome.facing_offset)) > tol.facing ||
        std::abs(q.outcome.turn_rate) > tol.turn_rate)
      continue;
    ++counted;
    const float v = std::hypot(q.outcome.speed_along, q.outcome.speed_across);
    EXPECT_GE(v, speeds->min);
    EXPECT_LE(v, speeds->max);
    min_seen |= v == speeds->min;
    max_seen |= v == speeds->max;
  }
  EXPECT_EQ(counted, speeds->sample_count);
  EXPECT_TRUE(min_seen && max_seen);
  // Turning: the range of turn rates at a walking speed includes both ways.
  const Result<MotionRange> turns = env.turn_rate_range(0.5f * (speeds->min + speeds->max));
  ASSERT_TRUE(turns.ok()) << turns.status().to_string();
  EXPECT_LT(turns->min, 0.0f);
  EXPECT_GT(turns->max, 0.0f);
}

TEST(Envelope, ErrorsAndEmptyAnswers) {
  const auto asset = small_walker_asset();
  ASSERT_TRUE(asset);
  const auto index = index_of(asset, 0.5f);
  ASSERT_TRUE(index);
  const Envelope env(index);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(env.speed_range(nan).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(env.speed_range(inf).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(env.turn_rate_range(-1.0f).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(env.turn_rate_range(nan).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(env.check_motion(-0.1f, 0.0f, 0.0f).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(env.check_motion(1.0f, nan, 0.0f).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(env.check_motion(1.0f, 0.0f, inf).status().code(), StatusCode::kInvalidArgument);
  // Far beyond anything the box holds.
  EXPECT_EQ(env.speed_range(100.0f).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(env.turn_rate_range(50.0f).status().code(), StatusCode::kNotFound);
  const Result<MotionCheck> far = env.check_motion(20.0f, 0.0f, 0.0f);
  ASSERT_TRUE(far.ok());
  EXPECT_FALSE(far->valid);
  EXPECT_GT(far->distance, env.tolerances().motion);
}

TEST(Envelope, CheckMotionFindsTheIndexsNearestSample) {
  const auto asset = small_walker_asset();
  ASSERT_TRUE(asset);
  // Every valid sample (the default), so that the source walk's own sample
  // is there to be found whatever the quality of its neighbours.
  const auto index = index_of(asset, ParamIndexOptions{}.min_quality);
  ASSERT_TRUE(index);
  const Envelope env(index);
  const Cycle& c = asset->cycle();
  const float v0 = c.cycle_length() / c.duration();
  const Result<MotionCheck> m = env.check_motion(v0, 0.0f, 0.0f);  // the source walk itself
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->valid);
  ParamMatch want;
  ASSERT_TRUE(index->find({outcome_of(v0, 0.0f, 0.0f)}, &want).ok());
  ParamMatch nearest;
  int count = 0;
  ASSERT_TRUE(index->nearest({outcome_of(v0, 0.0f, 0.0f)}, std::span(&nearest, 1), &count).ok());
  EXPECT_EQ(m->sample, nearest.sample);
  EXPECT_EQ(m->distance, nearest.distance);
  EXPECT_TRUE(index->holds(m->sample));
  EXPECT_NEAR(m->speed, v0, 0.2f);
}

}  // namespace
}  // namespace gait
