// Controller and PathFollower: inputs, standing, teleport.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gait/offline/bake.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/runtime/controller.h"
#include "gait/runtime/path_follower.h"
#include "test_support.h"

namespace gait {
namespace {

// A small bake of the built-in walker (no data files needed): facings of
// +-0.6 rad only, so a sideways walk is outside it.
std::shared_ptr<const ParamIndex> small_index() {
  static std::shared_ptr<const ParamIndex> index = [] {
    Character ch = builtin_character();
    Result<LegMap> legs = detect_leg_map(ch.skeleton);
    if (!legs.ok()) return std::shared_ptr<const ParamIndex>();
    Result<CycleAnalysis> a = analyze_cycle(ch, *legs);
    if (!a.ok()) return std::shared_ptr<const ParamIndex>();
    BakeOptions o;
    o.box.turn = {-1.5f, 1.5f, 13};
    o.box.stride = {0.0f, 1.5f, 16};
    o.box.facing = {-0.6f, 0.6f, 7};
    o.box.cadence = {0.6f, 1.4f, 5};
    Result<BakeResult> b = bake(a->cycle, o);
    if (!b.ok()) return std::shared_ptr<const ParamIndex>();
    Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(b->asset);
    return index.ok() ? *index : std::shared_ptr<const ParamIndex>();
  }();
  return index;
}

bool pose_finite(const Controller& c) {
  for (const Transform& t : c.model_pose())
    if (!is_finite(t.translation) || !std::isfinite(t.rotation.w)) return false;
  for (const Transform& t : c.local_pose())
    if (!is_finite(t.translation) || !std::isfinite(t.rotation.x)) return false;
  return is_finite(c.root_transform().translation);
}

std::unique_ptr<Controller> make() {
  Result<std::unique_ptr<Controller>> c = Controller::create(small_index());
  EXPECT_TRUE(c.ok()) << c.status().to_string();
  return c.ok() ? std::move(c).value() : nullptr;
}

#define MAKE_CONTROLLER(c) \
  auto c = make();         \
  ASSERT_NE(c, nullptr)

TEST(Controller, CreateRejectsNullIndexAndBadSettings) {
  ASSERT_NE(small_index(), nullptr) << "the built-in walker's bake has no valid sample";
  EXPECT_EQ(Controller::create(nullptr).status().code(), StatusCode::kInvalidArgument);
  ControllerSettings s;
  s.smoothing_time = 0.0f;
  EXPECT_EQ(Controller::create(small_index(), s).status().code(), StatusCode::kInvalidArgument);
  s = {};
  s.max_speed = -1.0f;
  EXPECT_EQ(Controller::create(small_index(), s).status().code(), StatusCode::kInvalidArgument);
  for (float clearance : {-0.01f, 0.2f, std::numeric_limits<float>::quiet_NaN()}) {
    s = {};
    s.leg_clearance = clearance;
    Result<std::unique_ptr<Controller>> c = Controller::create(small_index(), s);
    EXPECT_EQ(c.status().code(), StatusCode::kInvalidArgument) << clearance;
    EXPECT_NE(c.status().message().find("leg_clearance"), std::string::npos);
  }
  s = {};
  s.leg_clearance = 0.0f;
  EXPECT_TRUE(Controller::create(small_index(), s).ok());
}

TEST(Controller, RefusesNonFiniteAndNegativeInputWithoutChangingState) {
  MAKE_CONTROLLER(c);
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(c->tick(1.0f / 60, {0.0f, 1.0f}, 0.0f).ok());
  const Vec2 before = c->position();
  const float phase = c->cycle_frame();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(c->tick(nan, {0, 1}, 0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c->tick(-0.1f, {0, 1}, 0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c->tick(inf, {0, 1}, 0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c->tick(0.016f, {nan, 1}, 0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c->tick(0.016f, {0, inf}, 0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c->tick(0.016f, {0, 1}, nan).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c->teleport({nan, 0}, 0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(c->position(), before);
  EXPECT_EQ(c->cycle_frame(), phase);
  EXPECT_TRUE(pose_finite(*c));
}

TEST(Controller, ZeroAndHugeTicks) {
  MAKE_CONTROLLER(c);
  const Vec2 before = c->position();
  ASSERT_TRUE(c->tick(0.0f, {0, 1}, 0).ok());
  EXPECT_EQ(c->position(), before);
  TickReport r;
  ASSERT_TRUE(c->tick(1e6f, {0, 1}, 0, &r).ok());
  EXPECT_TRUE(r.clamped);
  EXPECT_GT(r.substeps, 1);
  EXPECT_TRUE(pose_finite(*c));
  // Huge velocities and headings are clamped by the valid region, not NaN.
  ASSERT_TRUE(c->tick(0.016f, {1e30f, -1e30f}, 1e30f).ok());
  EXPECT_TRUE(pose_finite(*c));
  EXPECT_LT(c->speed(), 5.0f);
}

TEST(Controller, StopsOnBothFeetWithNothingSlidingAndStartsAgain) {
  MAKE_CONTROLLER(c);
  for (int i = 0; i < 180; ++i) ASSERT_TRUE(c->tick(1.0f / 60, {0.0f, 1.1f}, 0.0f).ok());
  EXPECT_EQ(c->state(), LocomotionState::kWalking);
  EXPECT_GT(c->position().y, 1.0f);
  for (int i = 0; i < 120; ++i) ASSERT_TRUE(c->tick(1.0f / 60, {0.0f, 0.0f}, 0.0f).ok());
  ASSERT_EQ(c->state(), LocomotionState::kStanding);
  // Standing: both feet down and nothing moves for a second.
  for (int s = 0; s < kSideCount; ++s)
    EXPECT_NE(c->foot(static_cast<Side>(s)).phase, FootPhase::kFlying);
  const Vec3 l0 = c->foot(Side::kLeft).ankle_position, r0 = c->foot(Side::kRight).ankle_position;
  const Vec2 p0 = c->position();
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(c->tick(1.0f / 60, {0.0f, 0.0f}, 0.0f).ok());
  EXPECT_LT(glm::length(c->foot(Side::kLeft).ankle_position - l0), 1e-5f);
  EXPECT_LT(glm::length(c->foot(Side::kRight).ankle_position - r0), 1e-5f);
  EXPECT_EQ(c->position(), p0);
  // And off again.
  for (int i = 0; i < 120; ++i) ASSERT_TRUE(c->tick(1.0f / 60, {0.0f, 1.0f}, 0.0f).ok());
  EXPECT_EQ(c->state(), LocomotionState::kWalking);
  EXPECT_GT(c->position().y, p0.y + 0.5f);
}

// A stop target the last step cannot reach (3 m ahead, or behind): the
// fitted stride stays within 1.5 x the stride the stop began with (the
// earlier bound, relative to the stride of the previous tick, compounded
// to strides of 40 and 14 m/s), and a target behind does not stretch it.
TEST(Controller, StopTargetOutOfReachKeepsTheStrideBounded) {
  for (const float ahead : {3.0f, -2.0f}) {
    SCOPED_TRACE(ahead);
    MAKE_CONTROLLER(c);
    for (int i = 0; i < 180; ++i) ASSERT_TRUE(c->tick(1.0f / 60, {0.0f, 1.1f}, 0.0f).ok());
    ASSERT_EQ(c->state(), LocomotionState::kWalking);
    const float stride0 = c->params().stride;
    const Vec2 p0 = c->position();
    c->set_stop_target(p0 + Vec2(0.0f, ahead));
    float largest = 0.0f;
    for (int i = 0; i < 120 && c->state() != LocomotionState::kStanding; ++i) {
      ASSERT_TRUE(c->tick(1.0f / 60, {0.0f, 0.0f}, 0.0f).ok());
      largest = std::max(largest, c->params().stride);
    }
    EXPECT_EQ(c->state(), LocomotionState::kStanding);
    EXPECT_LE(largest, std::max(1.5f * stride0, 0.5f) + 1e-5f);
    if (ahead > 0.0f) {
      EXPECT_GT(largest, stride0);  // it did stretch toward the target
    } else {
      EXPECT_GE(c->position().y, p0.y);  // a target behind: no step back
      EXPECT_LE(largest, stride0 + 1e-5f);
    }
    EXPECT_TRUE(pose_finite(*c));
  }
}

// A foot plants where its Landing goal was going: the ankle moves little in
// the tick Supporting begins. The lock used to be the FK foot up to a tick
// after Supporting began, a jump of 1-3 cm in a strafe (the deformation
// moves the animated foot under the planted one), ~1 cm here.
TEST(Controller, FootPlantsWithoutAJump) {
  // Without the stride preference, so that stretched and shortened steps
  // (the animated foot sliding under the planted one) are chosen too.
  ParamIndexOptions io;
  io.stride_weight = 0.0f;
  ASSERT_NE(small_index(), nullptr);
  auto index = ParamIndex::build(small_index()->asset_ptr(), io);
  ASSERT_TRUE(index.ok()) << index.status().to_string();
  auto made = Controller::create(*index);
  ASSERT_TRUE(made.ok()) << made.status().to_string();
  Controller* c = made->get();
  float worst = 0.0f;
  int plants = 0;
  Vec3 prev[kSideCount];
  FootPhase was[kSideCount] = {FootPhase::kFlying, FootPhase::kFlying};
  for (int i = 0; i < 600; ++i) {
    // Walking +Z while facing 0.5 rad to the side, speed changing.
    const float speed = 1.0f + 0.5f * std::sin(0.01f * i);
    ASSERT_TRUE(c->tick(1.0f / 60, {0.0f, speed}, 0.5f).ok());
    for (int s = 0; s < kSideCount; ++s) {
      const FootState& f = c->foot(static_cast<Side>(s));
      if (i > 0 && f.phase == FootPhase::kSupporting && was[s] == FootPhase::kLanding) {
        worst = std::max(worst, glm::length(f.ankle_position - prev[s]));
        ++plants;
      }
      prev[s] = f.ankle_position;
      was[s] = f.phase;
    }
  }
  EXPECT_GE(plants, 10);
  EXPECT_LT(worst, 0.004f);
  std::printf("plants %d, largest ankle move as Supporting begins %.4f m\n", plants, worst);
}

TEST(Controller, TeleportAndResetKeepThePoseValid) {
  MAKE_CONTROLLER(c);
  ASSERT_TRUE(c->teleport({3.0f, -2.0f}, 1.0f).ok());
  EXPECT_NEAR(c->position().x, 3.0f, 1e-6f);
  EXPECT_NEAR(wrap_angle(yaw_of(c->root_transform().rotation) - 1.0f), 0.0f, 1e-3f);
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(c->tick(1.0f / 60, {1.0f, 0.0f}, kPi / 2).ok());
  c->reset();
  EXPECT_EQ(c->position(), Vec2(0.0f));
  EXPECT_EQ(c->state(), LocomotionState::kStanding);
  EXPECT_TRUE(pose_finite(*c));
}

TEST(Controller, WalksAPathAfterAnySequenceOfBadInputs) {
  MAKE_CONTROLLER(c);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float bad[] = {nan, -1.0f, std::numeric_limits<float>::infinity(), 1e9f, 0.0f, -0.0f};
  for (int i = 0; i < 200; ++i) {
    const float x = bad[i % 6], y = bad[(i / 6) % 6];
    (void)c->tick(bad[(i + 1) % 6], {x, y}, bad[(i + 2) % 6]);
    if (i % 17 == 0) (void)c->teleport({x, y}, y);
    if (i % 29 == 0) c->reset();
    ASSERT_TRUE(pose_finite(*c)) << "after bad input " << i;
  }
  c->reset();
  PathFollower f;
  const Vec2 target(2.0f, 4.0f);
  ASSERT_TRUE(f.set_target(c->position(), target).ok());
  FollowCommand cmd;
  for (int i = 0; i < 60 * 20 && !(cmd.arrived && c->state() == LocomotionState::kStanding); ++i)
    ASSERT_TRUE(f.step(*c, 1.0f / 60, &cmd).ok());
  EXPECT_TRUE(cmd.arrived);
  EXPECT_LT(glm::length(c->position() - target), 0.15f);
  EXPECT_TRUE(pose_finite(*c));
}

TEST(Controller, GivesUpFacingForVelocityOutsideTheQualitySpace) {
  // Facing +Z while asked to walk along +X at 0.3 m/s: the bake holds no
  // facing offset beyond 0.6 rad, so the nearest sample for the request as
  // given walks in place. The controller halves the offset until a sample
  // gives the speed: it walks along +X, facing between +Z and +X.
  MAKE_CONTROLLER(c);
  ASSERT_TRUE(c->teleport({0.0f, 0.0f}, 0.0f).ok());
  for (int i = 0; i < 60 * 8; ++i) ASSERT_TRUE(c->tick(1.0f / 60, {0.3f, 0.0f}, 0.0f).ok());
  EXPECT_EQ(c->state(), LocomotionState::kWalking);
  EXPECT_GT(c->position().x, 0.5f * 0.3f * 8.0f);  // at least half the asked-for progress
  EXPECT_LT(std::abs(c->position().y), 1.0f);  // turning from +Z onto +X: ~0.5 m
  const float facing = yaw_of(c->root_transform().rotation);
  EXPECT_GT(facing, 0.2f);      // turned toward the travel...
  EXPECT_LT(facing, kPi / 2 + 0.1f);  // ...no further than it
  EXPECT_LE(std::abs(c->params().facing), 0.6f + 1e-3f);  // within the valid offsets
}

TEST(PathFollower, RejectsBadPathsAndSlowsOnArrival) {
  PathFollower f;
  EXPECT_EQ(f.set_path({0, 0}, {}).code(), StatusCode::kInvalidArgument);
  const Vec2 bad[] = {{std::nanf(""), 0.0f}};
  EXPECT_EQ(f.set_path({0, 0}, bad).code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(f.set_target({0, 0}, {0, 10}).ok());
  const FollowCommand far = f.update({0.0f, 1.0f});
  const FollowCommand near = f.update({0.0f, 9.5f});
  EXPECT_NEAR(glm::length(far.velocity), f.settings().speed, 1e-4f);
  EXPECT_LT(glm::length(near.velocity), glm::length(far.velocity));
  EXPECT_NEAR(far.heading, 0.0f, 1e-4f);
  const FollowCommand done = f.update({0.0f, 9.99f});
  EXPECT_TRUE(done.arrived);
  EXPECT_EQ(glm::length(done.velocity), 0.0f);
}

TEST(PathFollower, FixedFacingStrafes) {
  PathFollowerSettings s;
  s.facing = 0.0f;
  PathFollower f(s);
  ASSERT_TRUE(f.set_target({0, 0}, {5, 0}).ok());
  const FollowCommand c = f.update({0.5f, 0.0f});
  EXPECT_NEAR(c.heading, 0.0f, 1e-6f);
  EXPECT_GT(c.velocity.x, 0.5f);
}

}  // namespace
}  // namespace gait
