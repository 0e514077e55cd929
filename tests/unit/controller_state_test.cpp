// Controller::save_state / load_state / clone: a restored controller ticks
// bit for bit as the one saved, over random commands; bad blobs are refused
// and change nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "gait/runtime/controller.h"
#include "test_support.h"
#include "walker_fixture.h"

namespace gait {
namespace {

std::shared_ptr<const ParamIndex> index_of(float quality_weight) {
  std::shared_ptr<const MotionAsset> asset = test::small_walker_asset();
  if (!asset) return nullptr;
  ParamIndexOptions o;
  o.quality_weight = quality_weight;
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(asset, o);
  return index.ok() ? *index : nullptr;
}

const std::shared_ptr<const ParamIndex>& walker_index() {
  static const std::shared_ptr<const ParamIndex> index = index_of(0.25f);
  return index;
}

std::unique_ptr<Controller> make(const ControllerSettings& s = {}) {
  Result<std::unique_ptr<Controller>> c = Controller::create(walker_index(), s);
  EXPECT_TRUE(c.ok()) << c.status().to_string();
  return c.ok() ? std::move(c).value() : nullptr;
}

std::vector<uint8_t> save(const Controller& c) {
  size_t size = 0;
  EXPECT_TRUE(c.save_state({}, &size).ok());
  std::vector<uint8_t> blob(size);
  EXPECT_TRUE(c.save_state(blob, &size).ok());
  return blob;
}

template <class T>
bool same_bytes(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// Every output of the last tick, bit for bit (FootState and FootEvent hold
// no padding that is not written: compared field by field).
void expect_same_outputs(const Controller& a, const Controller& b, int tick) {
  ASSERT_EQ(a.joint_count(), b.joint_count());
  ASSERT_EQ(std::memcmp(a.local_pose().data(), b.local_pose().data(),
                        a.local_pose().size_bytes()), 0) << "local pose, tick " << tick;
  ASSERT_EQ(std::memcmp(a.model_pose().data(), b.model_pose().data(),
                        a.model_pose().size_bytes()), 0) << "model pose, tick " << tick;
  const Transform ra = a.root_transform(), rb = b.root_transform();
  ASSERT_TRUE(same_bytes(ra, rb)) << "root, tick " << tick;
  ASSERT_TRUE(same_bytes(a.root_delta().translation, b.root_delta().translation)) << tick;
  ASSERT_TRUE(same_bytes(a.root_delta().yaw, b.root_delta().yaw)) << tick;
  for (int s = 0; s < kSideCount; ++s) {
    const FootState& fa = a.foot(static_cast<Side>(s));
    const FootState& fb = b.foot(static_cast<Side>(s));
    ASSERT_EQ(fa.phase, fb.phase) << tick;
    ASSERT_EQ(fa.locked, fb.locked) << tick;
    ASSERT_EQ(fa.contact_part, fb.contact_part) << tick;
    ASSERT_TRUE(same_bytes(fa.contact, fb.contact)) << tick;
    ASSERT_TRUE(same_bytes(fa.lock_position, fb.lock_position)) << tick;
    ASSERT_TRUE(same_bytes(fa.ankle_position, fb.ankle_position)) << tick;
    ASSERT_TRUE(same_bytes(fa.ik_residual, fb.ik_residual)) << tick;
  }
  ASSERT_EQ(a.events().size(), b.events().size()) << tick;
  for (size_t i = 0; i < a.events().size(); ++i) {
    const FootEvent& ea = a.events()[i];
    const FootEvent& eb = b.events()[i];
    ASSERT_EQ(ea.side, eb.side);
    ASSERT_EQ(ea.type, eb.type);
    ASSERT_TRUE(same_bytes(ea.time, eb.time) && same_bytes(ea.position, eb.position) &&
                same_bytes(ea.speed, eb.speed) && same_bytes(ea.cycle_frame, eb.cycle_frame))
        << "event " << i << ", tick " << tick;
  }
  ASSERT_EQ(a.events_dropped(), b.events_dropped()) << tick;
  ASSERT_EQ(a.state(), b.state()) << tick;
  ASSERT_TRUE(same_bytes(a.params(), b.params())) << tick;
  ASSERT_TRUE(same_bytes(a.quality(), b.quality())) << tick;
  ASSERT_TRUE(same_bytes(a.cycle_frame(), b.cycle_frame())) << tick;
}

// A random command stream: walks, stops and starts, strafes (facing away
// from the travel), hitches (long ticks that are split and clamped),
// teleports, engine position corrections and level-of-detail changes.
struct Commands {
  std::mt19937 rng;
  Vec2 velocity{0.0f};
  float heading = 0.0f;
  bool stop_at = false;
  explicit Commands(uint32_t seed) : rng(seed) {}
  float uniform(float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }

  struct Tick {
    float dt;
    Vec2 velocity;
    float heading;
    int action;  // 0 none, 1 teleport, 2 set_position, 3 lod, 4 stop at a target
    Vec2 where;
    float angle;
    ControllerLod lod;
  };
  Tick next() {
    if (pick(40) == 0) {
      switch (pick(4)) {
        case 0:  // stop, at a target now and then (a path follower's end)
          velocity = Vec2(0.0f);
          stop_at = pick(2) == 0;
          break;
        case 1: {                               // walk somewhere
          const float a = uniform(-3.1f, 3.1f), sp = uniform(0.3f, 1.8f);
          velocity = sp * Vec2(std::sin(a), std::cos(a));
          heading = a;
          break;
        }
        case 2: {  // strafe: face away from the travel
          const float a = uniform(-3.1f, 3.1f);
          velocity = uniform(0.3f, 1.0f) * Vec2(std::sin(a), std::cos(a));
          heading = a + uniform(-1.6f, 1.6f);
          break;
        }
        default: heading += uniform(-2.0f, 2.0f); break;  // turn
      }
    }
    Tick t{};
    t.dt = pick(60) == 0 ? uniform(0.05f, 0.8f) : (pick(3) == 0 ? 1.0f / 30.0f : 1.0f / 60.0f);
    if (pick(400) == 0) t.dt = 0.0f;
    t.velocity = velocity;
    t.heading = heading;
    const int r = pick(300);
    t.action = r == 0 ? 1 : r < 4 ? 2 : r < 6 ? 3 : 0;
    if (stop_at) {
      t.action = 4;
      stop_at = false;
    }
    t.where = Vec2(uniform(-0.1f, 0.1f), uniform(-0.1f, 0.1f));
    t.angle = uniform(-3.0f, 3.0f);
    t.lod.skip_leg_repair = pick(3) == 0;
    t.lod.tick_interval = pick(3) == 0 ? uniform(0.0f, 0.1f) : 0.0f;
    return t;
  }
};

void apply(Controller& c, const Commands::Tick& t) {
  switch (t.action) {
    case 1: ASSERT_TRUE(c.teleport(c.position() + 10.0f * t.where, t.angle).ok()); break;
    case 2:
      ASSERT_TRUE(c.set_position(Vec2(c.root_transform().translation.x,
                                      c.root_transform().translation.z) + t.where).ok());
      break;
    case 3: ASSERT_TRUE(c.set_lod(t.lod).ok()); break;
    case 4: {
      // Half a metre to a metre ahead along the path.
      const float d = 0.5f + 5.0f * std::abs(t.where.x);
      c.set_stop_target(c.position() + d * Vec2(std::sin(c.path_heading()), std::cos(c.path_heading())));
      break;
    }
    default: break;
  }
  ASSERT_TRUE(c.tick(t.dt, t.velocity, t.heading).ok());
}

void round_trip(const ControllerSettings& settings, uint32_t seed, int ticks) {
  ASSERT_NE(walker_index(), nullptr);
  auto a = make(settings);
  // The restored copy is another controller, driven into a state of its own
  // first, so that a member load_state() missed keeps a value of its own
  // rather than one that happens to be the same.
  auto b = make(settings);
  ASSERT_TRUE(a && b);
  Commands cmd(seed), other(seed + 1000);
  std::mt19937 when(seed + 7);
  bool following = false;
  int restores = 0, compared = 0;
  for (int i = 0; i < ticks; ++i) {
    const Commands::Tick t = cmd.next();
    apply(*a, t);
    if (following) {
      apply(*b, t);
      expect_same_outputs(*a, *b, i);
      if (::testing::Test::HasFatalFailure()) return;
      ++compared;
    } else {
      apply(*b, other.next());
    }
    if (std::uniform_int_distribution<int>(0, 199)(when) == 0) {
      // Save, let b wander off, restore into it.
      const std::vector<uint8_t> blob = save(*a);
      for (int k = 0; k < 20; ++k) apply(*b, other.next());
      const Status s = b->load_state(blob);
      ASSERT_TRUE(s.ok()) << s.to_string();
      ASSERT_EQ(save(*b), blob) << "the state saved again differs, tick " << i;
      following = true;
      ++restores;
    } else if (following && std::uniform_int_distribution<int>(0, 299)(when) == 0) {
      following = false;  // b goes its own way until the next restore
    }
    if (following && i % 97 == 0) ASSERT_EQ(save(*a), save(*b)) << "tick " << i;
  }
  EXPECT_GE(restores, ticks / 400);
  EXPECT_GE(compared, ticks / 4);
}

TEST(ControllerState, RestoredControllerTicksBitIdenticallyOverRandomCommands) {
  round_trip({}, 1, 10000);
}

TEST(ControllerState, RestoredPathRootControllerTicksBitIdentically) {
  ControllerSettings s;
  s.root_motion = RootMotion::kPath;
  round_trip(s, 2, 4000);
}

// A state saved while coming to a stand at a stop target, restored into a
// controller walking elsewhere: the outputs are the saved ones at once
// (before any tick), and the stop ends where and as it would have. Random
// commands rarely restore in the middle of a stop; this does it each time,
// at several points of the cycle (so toward either stand frame).
TEST(ControllerState, RestoredMidStopEndsAsTheSavedOne) {
  ASSERT_NE(walker_index(), nullptr);
  int stops = 0;
  for (int trial = 0; trial < 8; ++trial) {
    auto a = make();
    auto b = make();
    for (int i = 0; i < 60 + 7 * trial; ++i) ASSERT_TRUE(a->tick(1.0f / 60.0f, Vec2(0.0f, 1.2f), 0.0f).ok());
    const Vec2 ahead = a->position() + 0.8f * Vec2(std::sin(a->path_heading()), std::cos(a->path_heading()));
    a->set_stop_target(ahead);
    ASSERT_TRUE(a->tick(1.0f / 60.0f, Vec2(0.0f), 0.0f).ok());
    if (a->state() != LocomotionState::kStopping) continue;  // it was at a stand frame already
    ++stops;
    // b: walking the other way, then stopping without a target.
    for (int i = 0; i < 45 + 11 * trial; ++i) ASSERT_TRUE(b->tick(1.0f / 60.0f, Vec2(0.9f, -0.6f), 2.0f).ok());
    ASSERT_TRUE(b->tick(1.0f / 60.0f, Vec2(0.0f), 0.0f).ok());
    const Status s = b->load_state(save(*a));
    ASSERT_TRUE(s.ok()) << s.to_string();
    expect_same_outputs(*a, *b, -1);
    if (HasFatalFailure()) return;
    for (int i = 0; i < 120; ++i) {
      ASSERT_TRUE(a->tick(1.0f / 60.0f, Vec2(0.0f), 0.0f).ok());
      ASSERT_TRUE(b->tick(1.0f / 60.0f, Vec2(0.0f), 0.0f).ok());
      expect_same_outputs(*a, *b, i);
      if (HasFatalFailure()) return;
    }
    EXPECT_EQ(b->state(), LocomotionState::kStanding) << trial;
  }
  EXPECT_GE(stops, 6);
}

TEST(ControllerState, CloneTicksBitIdentically) {
  ASSERT_NE(walker_index(), nullptr);
  auto a = make();
  Commands cmd(3);
  for (int i = 0; i < 500; ++i) apply(*a, cmd.next());
  Result<std::unique_ptr<Controller>> b = a->clone();
  ASSERT_TRUE(b.ok());
  Commands c2 = cmd;
  for (int i = 0; i < 2000; ++i) {
    const Commands::Tick t = cmd.next();
    apply(*a, t);
    apply(**b, t);
    expect_same_outputs(*a, **b, i);
    if (HasFatalFailure()) return;
  }
  (void)c2;
}

TEST(ControllerState, SaveReportsSizeAndRefusesSmallBuffer) {
  auto a = make();
  size_t size = 0;
  ASSERT_TRUE(a->save_state({}, &size).ok());
  EXPECT_EQ(size, a->state_size());
  EXPECT_GT(size, 40u);
  std::vector<uint8_t> small(size - 1);
  size_t got = 0;
  EXPECT_EQ(a->save_state(small, &got).code(), StatusCode::kOutOfRange);
  EXPECT_EQ(got, size);
  EXPECT_EQ(a->save_state({}, nullptr).code(), StatusCode::kInvalidArgument);
}

TEST(ControllerState, BadBlobsAreRefusedAndChangeNothing) {
  ASSERT_NE(walker_index(), nullptr);
  auto a = make();
  Commands cmd(4);
  for (int i = 0; i < 300; ++i) apply(*a, cmd.next());
  const std::vector<uint8_t> good = save(*a);
  auto b = make();
  for (int i = 0; i < 100; ++i) apply(*b, cmd.next());
  const std::vector<uint8_t> before = save(*b);
  auto refused = [&](std::vector<uint8_t> blob, StatusCode code, const char* words) {
    const Status s = b->load_state(blob);
    EXPECT_EQ(s.code(), code) << s.to_string();
    EXPECT_NE(s.message().find(words), std::string::npos) << s.message();
    EXPECT_EQ(save(*b), before) << "a refused blob changed the controller";
  };
  refused({good.begin(), good.begin() + 20}, StatusCode::kCorrupt, "header");
  std::vector<uint8_t> v = good;
  v[0] = 'X';
  refused(v, StatusCode::kCorrupt, "tag");
  // A newer version, and the one before this layout (it had no held feet).
  v = good;
  v[8] = static_cast<uint8_t>(kControllerStateVersion + 1);
  refused(v, StatusCode::kUnsupported,
          ("version " + std::to_string(kControllerStateVersion + 1)).c_str());
  v = good;
  v[8] = static_cast<uint8_t>(kControllerStateVersion - 1);
  refused(v, StatusCode::kUnsupported,
          ("version " + std::to_string(kControllerStateVersion - 1)).c_str());
  v = good;
  v[100] ^= 1;
  refused(v, StatusCode::kCorrupt, "checksum");
  v = good;
  v.pop_back();
  refused(v, StatusCode::kCorrupt, "payload");
  // A NaN with a checksum that matches (a crafted blob): refused by the
  // checks of the values, not only by the checksum.
  v = good;
  const uint32_t nan_bits = 0x7fc00000u;
  // settings.max_speed (after the walk's direction flag and two enum bytes)
  std::memcpy(&v[40 + 3], &nan_bits, 4);
  uint64_t h = 14695981039346656037ull;
  for (size_t i = 40; i < v.size(); ++i) h = (h ^ v[i]) * 1099511628211ull;
  std::memcpy(&v[32], &h, 8);
  {
    const Status s = b->load_state(v);
    EXPECT_EQ(s.code(), StatusCode::kCorrupt) << s.to_string();
    EXPECT_EQ(save(*b), before);
  }
  // A member outside its range, checksum matching: refused by the member's
  // own check in the checking pass, before anything is written (the checks
  // once judged the controller's own value there, and caught the blob's
  // only in the assigning pass, after the members before it were written).
  // The member is found by its bits, a value that occurs once in the blob:
  // a foot's contact weight strictly inside (0, 1) (Landing or Departing).
  auto out_of_range = [&](auto get, float bad, const char* words) {
    auto d = make();
    float w = 0.0f;
    for (int i = 0; i < 600 && !(w > 0.0f && w < 1.0f); ++i) {
      apply(*d, cmd.next());
      w = d->foot(Side::kLeft).contact;
    }
    ASSERT_TRUE(w > 0.0f && w < 1.0f);
    const float value = get(*d);
    std::vector<uint8_t> blob = save(*d);
    uint32_t bits;
    std::memcpy(&bits, &value, 4);
    std::vector<size_t> at;
    for (size_t i = 40; i + 4 <= blob.size(); ++i)
      if (std::memcmp(&blob[i], &bits, 4) == 0) at.push_back(i);
    ASSERT_EQ(at.size(), 1u) << words << ": its bits should occur once in the blob";
    std::memcpy(&blob[at[0]], &bad, 4);
    uint64_t hh = 14695981039346656037ull;
    for (size_t i = 40; i < blob.size(); ++i) hh = (hh ^ blob[i]) * 1099511628211ull;
    std::memcpy(&blob[32], &hh, 8);
    const std::vector<uint8_t> kept = save(*b);
    const Status st = b->load_state(blob);
    EXPECT_EQ(st.code(), StatusCode::kCorrupt) << st.to_string();
    EXPECT_NE(st.message().find(words), std::string::npos) << st.message();
    EXPECT_EQ(save(*b), kept) << words << ": a refused blob changed the controller";
  };
  out_of_range([](const Controller& c) { return c.foot(Side::kLeft).contact; }, 2.0f,
               "contact weight");
  // Another index (other options: other preferences in the tree).
  std::shared_ptr<const ParamIndex> other = index_of(0.5f);
  ASSERT_NE(other, nullptr);
  ASSERT_NE(other->fingerprint(), walker_index()->fingerprint());
  auto c = Controller::create(other);
  ASSERT_TRUE(c.ok());
  const Status s = (*c)->load_state(good);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("another asset"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace gait
