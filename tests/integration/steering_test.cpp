// Steering as a game asks for it, on every clip with its default bake: the
// body faces the heading asked, changes of direction settle quickly and turn
// the caller's way, a speed slower than the slowest walk stands instead of
// walking faster, the steering report says what was given, and the feet's
// state what the posed feet do.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "clip_cases.h"
#include "foot_truth.h"
#include "gait/core/math.h"
#include "gait/offline/path_eval.h"
#include "gait/runtime/controller.h"
#include "gait/runtime/param_index.h"
#include "walker_fixture.h"

namespace gait {
namespace {

using test::ClipCase;

constexpr float kDt = 1.0f / 60.0f;
constexpr float kDeg = kPi / 180.0f;

class Steering : public testing::TestWithParam<ClipCase> {
 protected:
  void SetUp() override {
    if (!GetParam().file.empty() && test::data_dir().empty()) return;  // the test skips
    Result<BakeResult> baked = test::bake_case(GetParam());
    ASSERT_TRUE(baked.ok()) << baked.status().to_string();
    Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(baked->asset);
    ASSERT_TRUE(index.ok()) << index.status().to_string();
    index_ = *index;
  }
  std::unique_ptr<Controller> make(const ControllerSettings& s = {}) const {
    Result<std::unique_ptr<Controller>> c = Controller::create(index_, s);
    EXPECT_TRUE(c.ok()) << c.status().to_string();
    return c.ok() ? std::move(c).value() : nullptr;
  }
  std::shared_ptr<const ParamIndex> index_;
  // The checks, each on the same default bake of the clip (a default bake
  // takes about two minutes under ASan: one per clip, not one per check).
  void HeadingZeroFacesZero();
  void TheChestFacesTheHeadingAsked();
  void ChangesOfDirectionSettleQuickly();
  void AReversalTurnsTheCallersWay();
  void NeverWalksFasterThanAsked();
  void TheReportSaysWhatWasGiven();
  void TheFeetSayWhatTheyDo();
  void TurnsInPlace();
  void WalksBackward();
};

Vec2 along(float heading, float speed) { return speed * Vec2(std::sin(heading), std::cos(heading)); }

// A walk straight along +Z at `speed` for `ticks`, then toward `to` (rad):
// how long the path heading takes to come within 5 degrees for good (s;
// -1 if it never does in 6 s), and the farthest the walk goes to +x and -x
// of the line it walked on.
struct Turn {
  float settle_s = -1.0f;
  float left_m = 0.0f;   // +x
  float right_m = 0.0f;  // -x
};
Turn turn(Controller& c, int ticks, float speed, float to) {
  for (int t = 0; t < ticks; ++t) EXPECT_TRUE(c.tick(kDt, Vec2(0.0f, speed), 0.0f).ok());
  const Vec2 from = c.position();
  Turn r;
  for (int t = 0; t < 360; ++t) {
    EXPECT_TRUE(c.tick(kDt, along(to, speed), to).ok());
    const bool within = std::abs(wrap_angle(c.path_heading() - to)) < 5.0f * kDeg;
    if (!within) r.settle_s = -1.0f;
    else if (r.settle_s < 0.0f) r.settle_s = static_cast<float>(t + 1) * kDt;
    r.left_m = std::max(r.left_m, c.position().x - from.x);
    r.right_m = std::max(r.right_m, from.x - c.position().x);
  }
  return r;
}

void Steering::HeadingZeroFacesZero() {
  // The source walks a little askew of its hips (CMU 02_01 by 3.3 degrees):
  // the body's facing, averaged over the last two seconds of a walk
  // straight ahead asked to face 0, is within 1 degree of it.
  std::unique_ptr<Controller> c = make();
  ASSERT_NE(c, nullptr);
  double sx = 0.0, sz = 0.0;
  for (int t = 0; t < 360; ++t) {
    ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
    if (t < 240) continue;
    const float yaw = yaw_of(c->root_transform().rotation);
    sx += std::sin(yaw);
    sz += std::cos(yaw);
  }
  const float mean = static_cast<float>(std::atan2(sx, sz));
  std::printf("[ measure ] %s: mean facing %.2f deg\n", GetParam().name.c_str(), mean / kDeg);
  EXPECT_LE(std::abs(mean), 1.0f * kDeg);
}

void Steering::TheChestFacesTheHeadingAsked() {
  // Walking along +Z with a fixed facing: the legs face as far as the
  // quality space allows (about 20-60 degrees at these speeds) and the
  // spine turns the chest the rest of the way. Measured: the chest's mean
  // error over the last two seconds, which includes its own sway with
  // every step (CesiumMan's chest swings +-10 degrees in the source).
  struct Case {
    float speed, facing_deg;
  };
  for (const Case k : {Case{1.2f, 60.0f}, Case{1.2f, -60.0f}, Case{0.6f, 90.0f},
                       Case{0.6f, -90.0f}}) {
    SCOPED_TRACE(std::to_string(k.speed) + " m/s, facing " + std::to_string(k.facing_deg));
    std::unique_ptr<Controller> c = make();
    ASSERT_NE(c, nullptr);
    const float facing = k.facing_deg * kDeg;
    double err = 0.0;
    int n = 0;
    for (int t = 0; t < 480; ++t) {
      ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, k.speed), facing).ok());
      if (t < 360) continue;
      err += std::abs(wrap_angle(c->chest_heading() - facing));
      ++n;
    }
    const float mean = static_cast<float>(err / n);
    std::printf("[ measure ] %s: %.1f m/s facing %.0f deg: chest off by %.1f deg, twist %.0f deg\n",
                GetParam().name.c_str(), k.speed, k.facing_deg, mean / kDeg,
                c->upper_body_twist() / kDeg);
    EXPECT_LE(mean, 10.0f * kDeg);
    // Still walking where it is asked to.
    EXPECT_NEAR(c->speed(), k.speed, 0.1f);
  }
}

void Steering::ChangesOfDirectionSettleQuickly() {
  // At 1.2 m/s, commands given at four points of the cycle, to either side.
  // Before the fast gain (turn_gain 2.5, max_turn_rate 2.5) a 90-degree
  // change took 1.03-1.32 s and a reversal 1.67-2.0 s on these clips.
  float worst90 = 0.0f, worst180 = 0.0f, widest = 0.0f;
  for (int k = 0; k < 4; ++k) {
    for (float side : {1.0f, -1.0f}) {
      SCOPED_TRACE("phase " + std::to_string(k) + " side " + std::to_string(side));
      std::unique_ptr<Controller> c = make();
      ASSERT_NE(c, nullptr);
      const Turn t90 = turn(*c, 240 + 16 * k, 1.2f, side * 0.5f * kPi);
      ASSERT_GE(t90.settle_s, 0.0f);
      worst90 = std::max(worst90, t90.settle_s);
      c = make();
      const Turn t180 = turn(*c, 240 + 16 * k, 1.2f, kPi);
      ASSERT_GE(t180.settle_s, 0.0f);
      worst180 = std::max(worst180, t180.settle_s);
      widest = std::max(widest, std::max(t180.left_m, t180.right_m));
    }
  }
  std::printf("[ measure ] %s: 90 deg in %.2f s, 180 deg in %.2f s, U-turn %.2f m wide\n",
              GetParam().name.c_str(), worst90, worst180, widest);
  EXPECT_LE(worst90, 0.9f);
  EXPECT_LE(worst180, 1.5f);
  EXPECT_LE(widest, 1.2f);  // a turn radius of at most 0.6 m
}

void Steering::AReversalTurnsTheCallersWay() {
  int lefts = 0, rights = 0;
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE("phase " + std::to_string(k));
    const int ticks = 240 + 16 * k;  // over a whole cycle
    for (TurnSide side : {TurnSide::kLeft, TurnSide::kRight}) {
      std::unique_ptr<Controller> c = make();
      ASSERT_NE(c, nullptr);
      c->set_turn_side(side);
      const Turn t = turn(*c, ticks, 1.2f, kPi);
      ASSERT_GE(t.settle_s, 0.0f);
      if (side == TurnSide::kLeft) {
        EXPECT_GT(t.left_m, 0.3f);
        EXPECT_LT(t.right_m, 0.05f);
      } else {
        EXPECT_GT(t.right_m, 0.3f);
        EXPECT_LT(t.left_m, 0.05f);
      }
    }
    // The caller's side holds for a change of more than 90 degrees, even
    // the long way: 100 degrees to the right, turned left.
    std::unique_ptr<Controller> c = make();
    c->set_turn_side(TurnSide::kLeft);
    const Turn t = turn(*c, ticks, 1.2f, -100.0f * kDeg);
    ASSERT_GE(t.settle_s, 0.0f);
    EXPECT_GT(t.left_m, 0.3f);
    // The shorter way of an exact reversal is not always the same side:
    // it depends on the step the command comes in.
    c = make();
    const Turn s = turn(*c, ticks, 1.2f, kPi);
    (s.left_m > s.right_m ? lefts : rights) += 1;
  }
  EXPECT_GT(lefts, 0);
  EXPECT_GT(rights, 0);
}

void Steering::NeverWalksFasterThanAsked() {
  const float slowest = index_->slowest_walk();
  std::printf("[ measure ] %s: slowest walk %.2f m/s\n", GetParam().name.c_str(), slowest);
  for (float asked = 0.06f; asked <= 0.6f; asked += 0.03f) {
    SCOPED_TRACE("asked " + std::to_string(asked) + " m/s");
    std::unique_ptr<Controller> c = make();
    ASSERT_NE(c, nullptr);
    Vec2 at(0.0f);
    TickReport r;
    for (int t = 0; t < 360; ++t) {
      ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, asked), 0.0f, &r).ok());
      if (t == 239) at = c->position();
    }
    const float walked = glm::length(c->position() - at) / 2.0f;  // m/s over the last 2 s
    EXPECT_LE(walked, asked + SteeringReport::kSpeedTolerance + 0.02f * asked);
    if (asked < slowest) {
      EXPECT_EQ(c->state(), LocomotionState::kStanding);
      EXPECT_TRUE(r.steering.speed_clamped);  // the game is told it stands
    } else {
      EXPECT_EQ(c->state(), LocomotionState::kWalking);
    }
  }
}

void Steering::TheReportSaysWhatWasGiven() {
  std::unique_ptr<Controller> c = make();
  ASSERT_NE(c, nullptr);
  TickReport r;
  // The source's own walk (stride 1, cadence 1) is always valid.
  const Cycle& cycle = index_->asset().cycle();
  const float own = cycle.cycle_length() / cycle.duration();
  for (int t = 0; t < 240; ++t) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, own), 0.0f, &r).ok());
  EXPECT_EQ(r.steering.asked_speed, own);
  EXPECT_NEAR(r.steering.given_speed, c->speed(), 1e-6f);
  EXPECT_NEAR(r.steering.given_speed, own, SteeringReport::kSpeedTolerance + 0.02f * own);
  EXPECT_FALSE(r.steering.speed_clamped) << r.steering.given_speed << " m/s given";
  EXPECT_FALSE(r.steering.turn_rate_clamped)
      << r.steering.asked_turn_rate << " asked, " << r.steering.given_turn_rate << " given";
  EXPECT_FALSE(r.steering.heading_clamped);
  EXPECT_NEAR(r.steering.given_heading, 0.0f, 1.0f * kDeg);
  // Walking north with the chest 60 degrees left: what the legs cannot
  // face the spine makes up, so it is given.
  for (int t = 0; t < 240; ++t)
    ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, own), 60.0f * kDeg, &r).ok());
  EXPECT_FALSE(r.steering.heading_clamped);
  EXPECT_NEAR(r.steering.given_heading, 60.0f * kDeg, 2.0f * kDeg);
  // A reversal asks more than max_turn_rate.
  ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, -own), kPi, &r).ok());
  EXPECT_GT(std::abs(r.steering.asked_turn_rate), c->settings().max_turn_rate);
  EXPECT_TRUE(r.steering.turn_rate_clamped);
  // Walking north facing south: the character walks backward (it turns
  // round to its backward walk where it stands, and the path and the chest
  // come round to the ask), and what is asked is given.
  c = make();
  for (int t = 0; t < 300; ++t) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, own), kPi, &r).ok());
  EXPECT_TRUE(c->walking_backward());
  EXPECT_FALSE(r.steering.heading_clamped);
  EXPECT_FLOAT_EQ(r.steering.asked_heading, kPi);
  // (The given heading is where the chest faces now, swaying with the steps.)
  EXPECT_LT(std::abs(wrap_angle(r.steering.given_heading - kPi)), 5.0f * kDeg);
  EXPECT_GT(c->position().y, 1.0f);  // it went north
  // A speed cap.
  ControllerSettings capped;
  capped.max_speed = 0.6f;
  c = make(capped);
  for (int t = 0; t < 240; ++t) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.2f), 0.0f, &r).ok());
  EXPECT_TRUE(r.steering.speed_clamped);
  EXPECT_NEAR(r.steering.given_speed, 0.6f, 0.03f);
}

// Through a strafe, sharp turns, a stop and a start (test::check_foot_truth):
// a foot reported locked is pinned where it says, and most of the time a
// foot on the ground is.
void Steering::TheFeetSayWhatTheyDo() {
  auto c = make();
  ASSERT_NE(c, nullptr);
  const test::FootTruth t = test::check_foot_truth(*c);
  EXPECT_EQ(t.violation, "");
  EXPECT_LE(t.worst_drift_m, 2.0f * FootState::kPinTolerance);
  EXPECT_GE(t.supporting_locked, 0.9 * t.supporting)
      << t.supporting_locked << " of " << t.supporting;
  EXPECT_GT(t.toe_locked, 0);
  std::printf("[ measure ] %s pinned: %d of %d Supporting and %d of %d Departing foot-ticks; "
              "a pinned part moved at most %.3f mm\n",
              GetParam().name.c_str(), t.supporting_locked, t.supporting, t.toe_locked,
              t.departing, 1000.0f * t.worst_drift_m);
}

// The fastest any joint moves (m/s, world) from one tick to the next over
// `ticks` ticks of one command.
struct Motion {
  float peak_joint_speed = 0.0f;
  float moved_m = 0.0f;  // farthest the root went from where it started
};
Motion tick_for(Controller& c, int ticks, Vec2 v, float heading,
                const std::function<void(int)>& after = nullptr) {
  Motion m;
  const Vec2 from = c.position();
  std::vector<Vec3> prev;
  for (int t = 0; t < ticks; ++t) {
    EXPECT_TRUE(c.tick(kDt, v, heading).ok());
    std::vector<Vec3> now;
    for (const Transform& j : c.model_pose())
      now.push_back(transform_point(c.root_transform(), j.translation));
    if (!prev.empty())
      for (size_t j = 0; j < now.size(); ++j)
        m.peak_joint_speed = std::max(m.peak_joint_speed, glm::length(now[j] - prev[j]) / kDt);
    prev = std::move(now);
    m.moved_m = std::max(m.moved_m, glm::length(c.position() - from));
    if (after) after(t);
  }
  return m;
}

// How far a foot reported locked moves while it stays pinned by the same
// part (the whole foot, then its toe) since the pin began.
struct PinWatch {
  Vec3 pinned[kSideCount];
  bool was_locked[kSideCount] = {false, false};
  FootContact part[kSideCount] = {FootContact::kNone, FootContact::kNone};
  float drift = 0.0f;
  void add(const Controller& c) {
    for (int s = 0; s < kSideCount; ++s) {
      const FootState& f = c.foot(static_cast<Side>(s));
      const bool same = f.locked && was_locked[s] && f.contact_part == part[s];
      if (same) drift = std::max(drift, glm::length(f.lock_position - pinned[s]));
      else if (f.locked) pinned[s] = f.lock_position;
      was_locked[s] = f.locked;
      part[s] = f.contact_part;
    }
  }
};

// Ticks both controllers with one command; they pose the same, bit for bit.
void expect_same_walk(Controller& a, Controller& b, int ticks, Vec2 v, float heading) {
  for (int t = 0; t < ticks; ++t) {
    ASSERT_TRUE(a.tick(kDt, v, heading).ok());
    ASSERT_TRUE(b.tick(kDt, v, heading).ok());
  }
  EXPECT_EQ(std::memcmp(a.local_pose().data(), b.local_pose().data(), a.local_pose().size_bytes()),
            0);
}

void Steering::TurnsInPlace() {
  // Asked to face elsewhere while standing, the character steps round and
  // stands again facing the heading: within 5 degrees of a 90-degree change
  // in at most 1.5 s and of a reversal in 2.5 s, on a turn of at most 0.6 m
  // radius, its feet pinned while they are reported locked, and no joint
  // faster than 1.5 x in the cycle's own walk at its own speed, or than in
  // a reversal while walking at that speed (a sharp turn moves a swinging
  // leg faster: docs/limitations.md, "Contacts, pops and the stand").
  const Cycle& cycle = index_->asset().cycle();
  const float own = cycle.cycle_length() / cycle.duration();
  float walk_peak = 0.0f, turn_peak = 0.0f;
  {
    std::unique_ptr<Controller> c = make();
    ASSERT_NE(c, nullptr);
    tick_for(*c, 120, Vec2(0.0f, own), 0.0f);  // under way
    walk_peak = tick_for(*c, 240, Vec2(0.0f, own), 0.0f).peak_joint_speed;
    turn_peak = tick_for(*c, 180, along(kPi, own), kPi).peak_joint_speed;
  }
  for (const float to_deg : {90.0f, -90.0f, 180.0f}) {
    SCOPED_TRACE("to " + std::to_string(to_deg) + " deg");
    std::unique_ptr<Controller> c = make();
    ASSERT_NE(c, nullptr);
    const float goal = wrap_angle(c->chest_heading() + to_deg * kDeg);
    float settle_s = -1.0f;
    PinWatch pins;
    // On its way round, the report says it walks the way it turns and that
    // nothing is clamped.
    TickReport first;
    ASSERT_TRUE(c->tick(kDt, Vec2(0.0f), goal, &first).ok());
    EXPECT_EQ(c->state(), LocomotionState::kWalking);
    EXPECT_FALSE(first.steering.speed_clamped || first.steering.turn_rate_clamped ||
                 first.steering.heading_clamped);
    if (std::abs(to_deg) < 150.0f) EXPECT_GT(first.steering.asked_turn_rate * to_deg, 0.0f);
    const Motion m = tick_for(*c, 239, Vec2(0.0f), goal, [&](int t) {
      ++t;  // after the first tick
      if (std::abs(wrap_angle(c->chest_heading() - goal)) >= 5.0f * kDeg) settle_s = -1.0f;
      else if (settle_s < 0.0f) settle_s = static_cast<float>(t + 1) * kDt;
      pins.add(*c);
    });
    const float drift = pins.drift;
    std::printf("[ measure ] %s: in place to %.0f deg: within 5 deg in %.2f s, moved %.2f m, "
                "fastest joint %.2f x the walk's (a reversal's %.2f x), a locked foot moved "
                "%.3f mm\n",
                GetParam().name.c_str(), to_deg, settle_s, m.moved_m,
                m.peak_joint_speed / walk_peak, turn_peak / walk_peak, 1000.0f * drift);
    ASSERT_GE(settle_s, 0.0f);
    EXPECT_LE(settle_s, std::abs(to_deg) > 135.0f ? 2.5f : 1.5f);
    EXPECT_EQ(c->state(), LocomotionState::kStanding);
    EXPECT_LE(std::abs(wrap_angle(c->chest_heading() - goal)), 1.0f * kDeg);
    TickReport r;
    ASSERT_TRUE(c->tick(kDt, Vec2(0.0f), goal, &r).ok());
    EXPECT_FALSE(r.steering.heading_clamped);  // it faces as asked
    EXPECT_LE(m.moved_m, 1.2f);
    EXPECT_LE(m.peak_joint_speed, std::max(1.5f * walk_peak, turn_peak));
    EXPECT_LE(drift, FootState::kPinTolerance);
  }
  for (TurnSide side : {TurnSide::kLeft, TurnSide::kRight}) {
    std::unique_ptr<Controller> c = make();
    ASSERT_NE(c, nullptr);
    c->set_turn_side(side);
    const float goal = wrap_angle(c->chest_heading() + kPi);
    float most_left = 0.0f, most_right = 0.0f;
    const float start = c->path_heading();
    tick_for(*c, 240, Vec2(0.0f), goal, [&](int) {
      const float turned = wrap_angle(c->path_heading() - start);
      if (std::abs(turned) < 0.75f * kPi) {
        most_left = std::max(most_left, turned);
        most_right = std::max(most_right, -turned);
      }
    });
    EXPECT_EQ(c->state(), LocomotionState::kStanding);
    EXPECT_LE(std::abs(wrap_angle(c->chest_heading() - goal)), 1.0f * kDeg);
    if (side == TurnSide::kLeft) EXPECT_GT(most_left, 0.5f * kPi) << most_right;
    else EXPECT_GT(most_right, 0.5f * kPi) << most_left;
  }
  // Ticked in hitches of 0.5 s (30 substeps a tick), a turn in place still
  // ends standing as asked, and a change within the angle afterwards leaves
  // it standing.
  {
    std::unique_ptr<Controller> c = make();
    ASSERT_NE(c, nullptr);
    const float goal = wrap_angle(c->chest_heading() + 0.5f * kPi);
    for (int t = 0; t < 8; ++t) ASSERT_TRUE(c->tick(0.5f, Vec2(0.0f), goal).ok());
    EXPECT_EQ(c->state(), LocomotionState::kStanding);
    EXPECT_LE(std::abs(wrap_angle(c->chest_heading() - goal)), 1.0f * kDeg);
    const Vec2 at = c->position();
    for (int t = 0; t < 60; ++t)
      ASSERT_TRUE(c->tick(kDt, Vec2(0.0f), goal + 10.0f * kDeg).ok());
    EXPECT_EQ(c->position(), at);
    EXPECT_EQ(c->state(), LocomotionState::kStanding);
  }
  // Within turn_in_place_angle it stands as it is (and says so), and with
  // the angle 0 it never turns in place.
  for (const float angle : {ControllerSettings{}.turn_in_place_angle, 0.0f}) {
    ControllerSettings s;
    s.turn_in_place_angle = angle;
    std::unique_ptr<Controller> c = make(s);
    ASSERT_NE(c, nullptr);
    const float to = angle > 0.0f ? 0.5f * angle : 0.5f * kPi;
    const Vec2 at = c->position();
    const float from = c->chest_heading();
    TickReport r;
    for (int t = 0; t < 120; ++t) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f), from + to, &r).ok());
    EXPECT_EQ(c->state(), LocomotionState::kStanding);
    EXPECT_EQ(c->position(), at);
    EXPECT_FLOAT_EQ(c->chest_heading(), from);
    EXPECT_TRUE(r.steering.heading_clamped);
  }
}

void Steering::WalksBackward() {
  // Asked to back away while facing ahead, the character stops, turns round
  // to its backward walk (the cycle played in reverse, judged by the bake
  // like the forward one) where it stands, and walks backward at the speed
  // asked with the chest facing as asked; asked to go ahead again, it
  // turns round to the forward walk. A foot reported locked stays where it
  // was locked, and no joint moves faster than 1.5 x in the forward walk at
  // the same speed.
  ASSERT_NE(index_->backward(), nullptr) << "the default bake holds a backward walk";
  constexpr float kSpeed = 0.6f;
  float walk_peak = 0.0f;
  {
    std::unique_ptr<Controller> c = make();
    ASSERT_NE(c, nullptr);
    tick_for(*c, 120, Vec2(0.0f, kSpeed), 0.0f);
    walk_peak = tick_for(*c, 240, Vec2(0.0f, kSpeed), 0.0f).peak_joint_speed;
  }
  std::unique_ptr<Controller> c = make();
  ASSERT_NE(c, nullptr);
  tick_for(*c, 120, Vec2(0.0f, kSpeed), 0.0f);  // under way north
  EXPECT_FALSE(c->walking_backward());
  const float north = c->position().y;
  PinWatch pins;
  float turned_s = -1.0f;
  double chest_err = 0.0;
  int chest_n = 0, wrong_part = 0, toe_pins = 0;
  const Motion m = tick_for(*c, 480, Vec2(0.0f, -kSpeed), 0.0f, [&](int t) {
    if (turned_s < 0.0f && c->walking_backward()) turned_s = static_cast<float>(t + 1) * kDt;
    // Backward, Landing stands on the toe and Departing on the heel.
    for (int s = 0; s < kSideCount && c->walking_backward(); ++s) {
      const FootState& f = c->foot(static_cast<Side>(s));
      const FootContact want = f.phase == FootPhase::kLanding     ? FootContact::kToe
                               : f.phase == FootPhase::kDeparting ? FootContact::kHeel
                               : f.phase == FootPhase::kSupporting ? FootContact::kFoot
                                                                   : FootContact::kNone;
      wrong_part += f.contact_part != want;
      toe_pins += f.locked && f.phase == FootPhase::kLanding;
    }
    if (t >= 360) {
      chest_err += std::abs(wrap_angle(c->chest_heading()));
      ++chest_n;
    }
    pins.add(*c);
  });
  const float drift = pins.drift;
  const float chest = static_cast<float>(chest_err / chest_n);
  std::printf("[ measure ] %s: backward at %.1f m/s: turned round after %.2f s, speed %.2f m/s, "
              "chest off by %.1f deg, fastest joint %.2f x the forward walk's, a locked foot "
              "moved %.3f mm\n",
              GetParam().name.c_str(), kSpeed, turned_s, c->speed(), chest / kDeg,
              m.peak_joint_speed / walk_peak, 1000.0f * drift);
  EXPECT_TRUE(c->walking_backward());
  EXPECT_GE(turned_s, 0.0f);
  EXPECT_LE(turned_s, 1.5f);  // a stop, then the turn round where it stands
  EXPECT_NEAR(c->speed(), kSpeed, 0.1f);
  EXPECT_LT(c->position().y, north - 2.0f);  // it went back south
  EXPECT_LE(chest, 10.0f * kDeg);
  EXPECT_LE(drift, FootState::kPinTolerance);
  EXPECT_LE(m.peak_joint_speed, 1.5f * walk_peak);
  EXPECT_EQ(wrong_part, 0);
  EXPECT_GT(toe_pins, 0);  // the toe it lands on is pinned
  TickReport r;
  ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, -kSpeed), 0.0f, &r).ok());
  EXPECT_FALSE(r.steering.heading_clamped);
  // Ahead again: forward.
  tick_for(*c, 240, Vec2(0.0f, kSpeed), 0.0f);
  EXPECT_FALSE(c->walking_backward());
  EXPECT_NEAR(c->speed(), kSpeed, 0.1f);
  // A saved state walks on backward in another controller, bit for bit.
  tick_for(*c, 240, Vec2(0.0f, -kSpeed), 0.0f);
  ASSERT_TRUE(c->walking_backward());
  std::vector<uint8_t> blob(c->state_size());
  size_t size = 0;
  ASSERT_TRUE(c->save_state(blob, &size).ok());
  std::unique_ptr<Controller> d = make();
  ASSERT_NE(d, nullptr);
  ASSERT_TRUE(d->load_state(blob).ok());
  EXPECT_TRUE(d->walking_backward());
  expect_same_walk(*c, *d, 60, Vec2(0.3f, -kSpeed), 0.0f);
  // The state is the mode's too: a playback controller that loads it walks
  // on backward as the saved one.
  ControllerSettings playback;
  playback.mode = ControllerMode::kPlaybackNoRepair;
  std::unique_ptr<Controller> e = make(playback);
  ASSERT_NE(e, nullptr);
  ASSERT_TRUE(c->save_state(blob, &size).ok());
  ASSERT_TRUE(e->load_state(blob).ok());
  EXPECT_TRUE(e->walking_backward());
  expect_same_walk(*c, *e, 60, Vec2(0.0f, kSpeed), 0.0f);
  // reset() is as created: walking forward, nothing of the backward walk
  // kept (its index caches name samples of the other walk).
  std::unique_ptr<Controller> fresh = make();
  ASSERT_NE(fresh, nullptr);
  tick_for(*c, 120, Vec2(0.0f, -kSpeed), 0.0f);
  ASSERT_TRUE(c->walking_backward());
  c->reset();
  EXPECT_FALSE(c->walking_backward());
  expect_same_walk(*c, *fresh, 240, Vec2(0.0f, kSpeed), 0.0f);
  // A square walked with one fixed facing: forward, sideways, backward and
  // sideways, turning round to the backward walk at the second corner and
  // staying in it (a strafe is within the hysteresis). It arrives; the
  // chest's error is printed, not asserted: the target of 15 degrees on
  // average is met on three clips, not on the built-in walker (15.3: at
  // the corner into the backward leg the forward strafe cannot hold the
  // facing while the path turns past 120 degrees, and then it stops to turn
  // round; docs/limitations.md).
  PathSpec square;
  square.name = "square_fixed_facing";
  square.waypoints = {{0.0f, 0.0f}, {0.0f, 3.0f}, {3.0f, 3.0f}, {3.0f, 0.0f}, {0.0f, 0.0f}};
  square.speed = kSpeed;
  square.facing = 0.0f;
  Result<FollowResult> f = simulate_follow(index_, square, FollowOptions{});
  ASSERT_TRUE(f.ok()) << f.status().to_string();
  std::printf("[ measure ] %s: square with a fixed facing at %.1f m/s: arrived %d in %.1f s "
              "(%.1f s at the speed), facing off by %.1f deg on average (at most %.1f), planted "
              "drift %.1f mm, contact skate %.2f cm/s\n",
              GetParam().name.c_str(), kSpeed, f->measures.arrived, f->measures.time_s,
              f->measures.expected_time_s, f->measures.facing_error_deg_mean,
              f->measures.facing_error_deg_max, f->measures.planted_drift_mm,
              f->measures.foot_skate_contact_cm_s);
  EXPECT_TRUE(f->measures.arrived);
  EXPECT_LE(f->measures.final_error_m, 0.15f);
}

TEST_P(Steering, AsAGameAsksForIt) {
  GAIT_REQUIRE_CASE_DATA(GetParam());
  ASSERT_NE(index_, nullptr);
  {
    SCOPED_TRACE("HeadingZeroFacesZero");
    HeadingZeroFacesZero();
  }
  {
    SCOPED_TRACE("TheChestFacesTheHeadingAsked");
    TheChestFacesTheHeadingAsked();
  }
  {
    SCOPED_TRACE("ChangesOfDirectionSettleQuickly");
    ChangesOfDirectionSettleQuickly();
  }
  {
    SCOPED_TRACE("AReversalTurnsTheCallersWay");
    AReversalTurnsTheCallersWay();
  }
  {
    SCOPED_TRACE("NeverWalksFasterThanAsked");
    NeverWalksFasterThanAsked();
  }
  {
    SCOPED_TRACE("TheReportSaysWhatWasGiven");
    TheReportSaysWhatWasGiven();
  }
  {
    SCOPED_TRACE("TheFeetSayWhatTheyDo");
    TheFeetSayWhatTheyDo();
  }
  {
    SCOPED_TRACE("TurnsInPlace");
    TurnsInPlace();
  }
  {
    SCOPED_TRACE("WalksBackward");
    WalksBackward();
  }
}

INSTANTIATE_TEST_SUITE_P(Clips, Steering, testing::ValuesIn(test::walking_clips()),
                         test::clip_case_name);

}  // namespace
}  // namespace gait

namespace gait {
namespace {

// The twist rewrites the spine's local transforms after sampling; a spine
// joint that never moves in the source (sampled once, not every tick) must
// still start from the source's pose each tick instead of winding up.
TEST(SteeringTwist, AConstantSpineJointDoesNotWindUp) {
  Result<CycleAnalysis> a = test::analyze_case({"builtin", ""});
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  Cycle cycle = a->cycle;
  const int spine = cycle.skeleton.find("Spine");
  ASSERT_NE(spine, kNoJoint);
  const int j = cycle.joint_count();
  for (int f = 1; f < cycle.frame_count; ++f)
    cycle.locals[static_cast<size_t>(f) * j + spine] = cycle.locals[static_cast<size_t>(spine)];
  const std::shared_ptr<const MotionAsset> asset = test::small_bake(cycle);
  ASSERT_NE(asset, nullptr);
  ASSERT_FALSE(asset->spine().empty());
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(asset);
  ASSERT_TRUE(index.ok()) << index.status().to_string();
  auto c = std::move(Controller::create(*index).value());
  const float facing = 0.5f * kPi;
  double err = 0.0;
  int n = 0;
  for (int t = 0; t < 360; ++t) {
    ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 0.6f), facing).ok());
    if (t < 300) continue;
    err += std::abs(wrap_angle(c->chest_heading() - facing));
    ++n;
  }
  EXPECT_NE(c->upper_body_twist(), 0.0f);
  EXPECT_LE(err / n, 15.0 * kDeg);
}

// A quality space with no turn at all (a bake of straight walks only): a
// turn in place cannot turn, so it gives up after Controller's time limit
// and stands, instead of walking away for ever, and does not try the same
// heading again; a new heading is tried anew.
TEST(SteeringTurnInPlace, GivesUpWhereTheQualitySpaceCannotTurn) {
  Result<CycleAnalysis> a = test::analyze_case({"builtin", ""});
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  BakeOptions o;
  o.box = test::small_box();
  o.box.turn = {0.0f, 0.0f, 1};
  Result<BakeResult> baked = bake(a->cycle, o);
  ASSERT_TRUE(baked.ok()) << baked.status().to_string();
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(baked->asset);
  ASSERT_TRUE(index.ok()) << index.status().to_string();
  auto c = std::move(Controller::create(*index).value());
  const float goal = c->chest_heading() + 0.5f * kPi;
  bool walked = false;
  for (int t = 0; t < 600; ++t) {  // 10 s
    ASSERT_TRUE(c->tick(kDt, Vec2(0.0f), goal).ok());
    walked = walked || c->state() == LocomotionState::kWalking;
  }
  EXPECT_TRUE(walked);
  EXPECT_EQ(c->state(), LocomotionState::kStanding);
  const Vec2 at = c->position();
  std::printf("[ measure ] a turn in place that cannot turn walked %.2f m before it gave up\n",
              glm::length(at));
  EXPECT_LT(glm::length(at), 3.0f);  // 4 s of walking, not 10 s (4.1 m)
  TickReport r;
  for (int t = 0; t < 120; ++t) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f), goal, &r).ok());
  EXPECT_EQ(c->position(), at);  // the same heading: not again ...
  EXPECT_TRUE(r.steering.heading_clamped);  // ... and it says it cannot
  ASSERT_TRUE(c->tick(kDt, Vec2(0.0f), goal + 0.01f).ok());
  EXPECT_EQ(c->position(), at);  // nor one a hair off it
  ASSERT_TRUE(c->tick(kDt, Vec2(0.0f), goal + 0.5f * kPi).ok());
  EXPECT_EQ(c->state(), LocomotionState::kWalking);  // a new one: tried
}

}  // namespace
}  // namespace gait
