// The backward walk's parts: reversed() plays a cycle backward as a cycle
// of its own, and foot_target() gives the contacts of a backward walk
// (the toe down first in Landing, the heel last in Departing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gait/runtime/cycle.h"
#include "gait/runtime/leg_solver.h"
#include "synthetic_cycle.h"

namespace gait {
namespace {

// A walk of 8 frames along +Z, 0.1 m a frame with a sway, the yaw wobbling,
// each joint's local rotation marking its frame.
Cycle marked_cycle() {
  constexpr int kFrames = 8;
  Cycle c = test::two_leg_cycle(kFrames);
  c.locals.clear();
  for (int f = 0; f < kFrames; ++f)
    for (int j = 0; j < c.joint_count(); ++j) {
      Transform t = c.skeleton.rest[j];
      t.rotation = glm::angleAxis(0.01f * static_cast<float>(f + 1), Vec3(1.0f, 0.0f, 0.0f));
      c.locals.push_back(t);
    }
  c.root.clear();
  for (int f = 0; f <= kFrames; ++f)
    c.root.push_back({0.02f * std::sin(static_cast<float>(f)), 0.1f * static_cast<float>(f),
                      0.03f * std::cos(static_cast<float>(f))});
  c.phases[0] = test::phase_runs(kFrames, 0, 3, 1, 2);
  c.phases[1] = test::phase_runs(kFrames, 4, 3, 1, 2);
  return c;
}

float angle_between(const Quat& a, const Quat& b) {
  return 2.0f * std::acos(std::min(1.0f, std::abs(glm::dot(a, b))));
}

TEST(BackwardWalk, ReversedPlaysTheCycleBackward) {
  const Cycle f = marked_cycle();
  ASSERT_TRUE(f.validate().ok()) << f.validate().to_string();
  const Cycle r = reversed(f);
  ASSERT_TRUE(r.validate().ok()) << r.validate().to_string();
  EXPECT_TRUE(r.backward);
  EXPECT_FALSE(f.backward);
  const int n = f.frame_count;
  ASSERT_EQ(r.frame_count, n);
  for (int i = 0; i < n; ++i) {
    // The same pose at the mirrored frame.
    const auto a = r.frame(i), b = f.frame((n - i) % n);
    for (int j = 0; j < f.joint_count(); ++j)
      EXPECT_EQ(a[j].rotation, b[j].rotation) << "frame " << i << " joint " << j;
    for (int s = 0; s < kSideCount; ++s) {
      const FootPhase p = f.phases[s][static_cast<size_t>((n - i) % n)];
      const FootPhase want = p == FootPhase::kLanding     ? FootPhase::kDeparting
                             : p == FootPhase::kDeparting ? FootPhase::kLanding
                                                          : p;
      EXPECT_EQ(r.phases[s][static_cast<size_t>(i)], want) << "frame " << i << " side " << s;
    }
  }
  // The root traced back and turned half round: from the origin along +Z,
  // each step the forward one's, the body facing the other way.
  EXPECT_EQ(r.root[0].x, 0.0f);
  EXPECT_EQ(r.root[0].z, 0.0f);
  EXPECT_NEAR(r.cycle_length(), f.cycle_length(), 1e-6f);
  EXPECT_GT(r.root[static_cast<size_t>(n)].z, 0.0f);
  for (int i = 0; i < n; ++i) {
    const RootFrame& a0 = r.root[static_cast<size_t>(i)];
    const RootFrame& a1 = r.root[static_cast<size_t>(i + 1)];
    const RootFrame& b0 = f.root[static_cast<size_t>(n - i - 1)];
    const RootFrame& b1 = f.root[static_cast<size_t>(n - i)];
    EXPECT_NEAR(a1.x - a0.x, b1.x - b0.x, 1e-6f) << "step " << i;
    EXPECT_NEAR(a1.z - a0.z, b1.z - b0.z, 1e-6f) << "step " << i;
    EXPECT_NEAR(std::abs(wrap_angle(a0.yaw - f.root[static_cast<size_t>(n - i)].yaw)), kPi, 1e-5f);
  }
  // Played backward twice, it is the forward walk again.
  const Cycle ff = reversed(r);
  EXPECT_FALSE(ff.backward);
  for (size_t i = 0; i < f.locals.size(); ++i) EXPECT_EQ(ff.locals[i].rotation, f.locals[i].rotation);
  for (int s = 0; s < kSideCount; ++s) EXPECT_EQ(ff.phases[s], f.phases[s]);
  for (size_t i = 0; i < f.root.size(); ++i) {
    EXPECT_NEAR(ff.root[i].x, f.root[i].x, 1e-6f);
    EXPECT_NEAR(ff.root[i].z, f.root[i].z, 1e-6f);
    EXPECT_NEAR(wrap_angle(ff.root[i].yaw - f.root[i].yaw), 0.0f, 1e-5f);
  }
}

// A foot that the animation rolls down onto its heel about its toe (a
// backward Landing) or lifts about its heel (a backward Departing), with
// the deformed animation 4 cm off its lock.
struct Roll {
  Vec3 tip_local{0.0f, -0.05f, 0.15f};
  FootLock lock{{0.1f, 0.08f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f, 0.0f}};
  Vec3 drift{0.0f, 0.0f, -0.04f};
  Quat source(float pitch) const { return glm::angleAxis(pitch, Vec3(1.0f, 0.0f, 0.0f)); }
  FootTarget fk(float pitch) const {
    const Quat r = source(pitch);
    const Vec3 toe = lock.position + lock.rotation * tip_local + drift;  // the FK toe stays put
    return {toe - r * tip_local, r};
  }
  FootTarget goal(FootPhase phase, float progress, float pitch, bool backward = true) const {
    PhaseState ph;
    ph.phase = phase;
    ph.progress = progress;
    ph.backward = backward;
    return foot_target(ph, fk(pitch), source(pitch), lock, tip_local, /*hold_to_lift=*/true);
  }
  Vec3 toe(const FootTarget& t) const { return t.position + t.rotation * tip_local; }
};

TEST(BackwardWalk, LandingHoldsTheToeWhileTheFootRollsDown) {
  const Roll r;
  const Vec3 locked_toe = r.toe({r.lock.position, r.lock.rotation});
  // From the toe's touch-down (the heel 0.4 rad up) to the flat foot.
  for (int k = 0; k <= 8; ++k) {
    const float p = 0.125f * static_cast<float>(k);
    const FootTarget g = r.goal(FootPhase::kLanding, p, -0.4f * (1.0f - p));
    const Vec3 toe = r.toe(g);
    EXPECT_NEAR(toe.x, locked_toe.x, 1e-5f) << "progress " << p;
    EXPECT_NEAR(toe.z, locked_toe.z, 1e-5f) << "progress " << p;
  }
  // At the start the foot is turned as the animation turns it; at the end
  // it is the lock (Supporting's goal).
  EXPECT_LT(angle_between(r.goal(FootPhase::kLanding, 0.0f, -0.4f).rotation, r.source(-0.4f)), 1e-3f);
  EXPECT_LT(glm::length(r.goal(FootPhase::kLanding, 1.0f, 0.0f).position - r.lock.position), 1e-5f);
  // Forward, Landing holds the ankle instead: the toe moves as the foot
  // comes down.
  const Vec3 fwd_toe = r.toe(r.goal(FootPhase::kLanding, 0.25f, -0.3f, /*backward=*/false));
  EXPECT_GT(std::abs(fwd_toe.z - locked_toe.z), 1e-3f);
}

TEST(BackwardWalk, DepartingHoldsTheAnkleAsTheHeelLeavesLast) {
  const Roll r;
  for (int k = 0; k <= 8; ++k) {
    const float p = 0.125f * static_cast<float>(k);
    const FootTarget g = r.goal(FootPhase::kDeparting, p, 0.4f * p);
    EXPECT_NEAR(g.position.x, r.lock.position.x, 1e-6f) << "progress " << p;
    EXPECT_NEAR(g.position.z, r.lock.position.z, 1e-6f) << "progress " << p;
  }
  // It leaves Supporting's goal, and ends at the animation's height and
  // turn, the horizontal offset left to the swing.
  EXPECT_LT(glm::length(r.goal(FootPhase::kDeparting, 0.0f, 0.0f).position - r.lock.position), 1e-6f);
  const FootTarget end = r.goal(FootPhase::kDeparting, 1.0f, 0.4f);
  EXPECT_NEAR(end.position.y, r.fk(0.4f).position.y, 1e-6f);
  EXPECT_LT(angle_between(end.rotation, r.source(0.4f)), 1e-3f);
  // Forward, the same Departing pivots on the toe: the ankle moves.
  const FootTarget f = r.goal(FootPhase::kDeparting, 0.5f, 0.2f, /*backward=*/false);
  EXPECT_GT(std::hypot(f.position.x - r.lock.position.x, f.position.z - r.lock.position.z), 1e-3f);
}

}  // namespace
}  // namespace gait
