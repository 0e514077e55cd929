// PathFollower progress on a dense path: 100,000 waypoints over 10 m give
// the same commands as the two-point path they trace (progress used to move
// at most one segment an update, so it fell behind a walking character and
// steered it back).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "gait/runtime/path_follower.h"

namespace gait {
namespace {

// A character walking straight along +Z at 1.2 m/s, ticked at 60 Hz,
// commanded by `f`: its remaining distance and the heading it is given.
struct Walk {
  std::vector<float> remaining, heading;
};
Walk walk(PathFollower& f, int ticks) {
  Walk w;
  for (int t = 0; t < ticks; ++t) {
    const Vec2 at(0.0f, 0.02f * t);
    const FollowCommand c = f.update(at);
    w.remaining.push_back(c.remaining);
    w.heading.push_back(c.heading);
  }
  return w;
}

TEST(PathFollowerProgress, ADensePathIsFollowedAsTheLineItTraces) {
  std::vector<Vec2> dense;
  for (int i = 1; i <= 100000; ++i) dense.push_back(Vec2(0.0f, 10.0f * i / 100000.0f));
  PathFollower sparse_f, dense_f;
  ASSERT_TRUE(sparse_f.set_path(Vec2(0.0f), std::vector<Vec2>{Vec2(0.0f, 10.0f)}).ok());
  ASSERT_TRUE(dense_f.set_path(Vec2(0.0f), dense).ok());
  const Walk a = walk(sparse_f, 400), b = walk(dense_f, 400);  // 8 m
  for (size_t t = 0; t < a.remaining.size(); ++t) {
    ASSERT_NEAR(b.remaining[t], a.remaining[t], 2e-3f) << "tick " << t;
    ASSERT_NEAR(b.heading[t], a.heading[t], 1e-3f) << "tick " << t;
  }
  EXPECT_NEAR(b.remaining.back(), 10.0f - 0.02f * 399, 2e-3f);
}

TEST(PathFollowerProgress, AJumpAheadAlongADensePathIsCaughtUpAtOnce) {
  // A teleport 3 m along a path of 1 mm segments: the next update knows.
  std::vector<Vec2> dense;
  for (int i = 1; i <= 10000; ++i) dense.push_back(Vec2(0.0f, i * 0.001f));
  PathFollower f;
  ASSERT_TRUE(f.set_path(Vec2(0.0f), dense).ok());
  f.update(Vec2(0.0f));
  // Within the lookahead of the current segment's end at each step: the
  // walk forward continues while the next segment is closer.
  const FollowCommand c = f.update(Vec2(0.0f, 0.5f));
  EXPECT_NEAR(c.remaining, 9.5f, 2e-3f);
}

}  // namespace
}  // namespace gait
