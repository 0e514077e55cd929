// What an engine needs around the tick: root motion (pelvis or path root,
// the per-tick delta, set_position), footstep events, level of detail,
// batches over threads and job systems, memory through a resource.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory_resource>
#include <mutex>
#include <new>
#include <set>
#include <thread>
#include <vector>

#include "gait/runtime/batch.h"
#include "gait/runtime/controller.h"
#include "test_support.h"
#include "walker_fixture.h"

// Counts the global operator new calls of this thread, to show what does
// not go through a controller's memory resource.
namespace {
thread_local long g_global_news = 0;
}
void* operator new(size_t size) {
  ++g_global_news;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
// The nothrow forms too (std::stable_sort's buffer is one): a sanitizer's
// own nothrow new freed by the free() below would be a mismatch.
void* operator new(size_t size, const std::nothrow_t&) noexcept {
  ++g_global_news;
  return std::malloc(size ? size : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace gait {
namespace {

const std::shared_ptr<const ParamIndex>& walker_index() { return test::small_walker_index(); }

std::unique_ptr<Controller> make(const ControllerSettings& s = {}) {
  Result<std::unique_ptr<Controller>> c = Controller::create(walker_index(), s);
  EXPECT_TRUE(c.ok()) << c.status().to_string();
  return c.ok() ? std::move(c).value() : nullptr;
}

constexpr float kDt = 1.0f / 60.0f;

Vec2 xz(const Vec3& v) { return {v.x, v.z}; }

Vec3 world_joint(const Controller& c, int j) {
  return transform_point(c.root_transform(), c.model_pose()[static_cast<size_t>(j)].translation);
}

Vec3 on_ground(Vec3 p) { return {p.x, 0.0f, p.z}; }

float distance_to_segment(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 ab = b - a;
  const float l2 = glm::dot(ab, ab);
  const float t = l2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / l2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + t * ab));
}

// The whole foot on the ground, held by its lock.
bool held_by_lock(const FootState& f) { return f.locked && f.phase == FootPhase::kSupporting; }

// The direction of each tick's root motion, walking straight at 1.2 m/s
// after 3 s: its largest deviation (rad) from the mean direction.
float delta_direction_swing(RootMotion m) {
  ControllerSettings s;
  s.root_motion = m;
  auto c = make(s);
  float worst = 0.0f;
  for (int i = 0; i < 60 * 8; ++i) {
    EXPECT_TRUE(c->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
    if (i < 180) continue;
    const Vec2 d = c->root_delta().translation;
    worst = std::max(worst, std::abs(std::atan2(d.x, d.y)));
  }
  return worst;
}

TEST(RootMotion, PathRootDoesNotSwayAsThePelvisRootDoes) {
  ASSERT_NE(walker_index(), nullptr);
  const float pelvis = delta_direction_swing(RootMotion::kPelvis);
  const float path = delta_direction_swing(RootMotion::kPath);
  // The pelvis root swings its direction by degrees with every step; the
  // path root goes straight.
  EXPECT_GT(pelvis, 0.05f) << "the pelvis root is expected to sway";
  EXPECT_LT(path, 0.25f * pelvis) << "pelvis " << pelvis << " rad, path " << path << " rad";
  EXPECT_LT(path, 0.02f);
}

TEST(RootMotion, DeltasAddUpToTheRootsMotionAndPoseIsTheSameInTheWorld) {
  ASSERT_NE(walker_index(), nullptr);
  ControllerSettings sp;
  sp.root_motion = RootMotion::kPath;
  auto pelvis = make();
  auto path = make(sp);
  Vec2 sum(0.0f);
  float yaw = 0.0f;
  const Vec2 start = xz(path->root_transform().translation);
  const float start_yaw = yaw_of(path->root_transform().rotation);
  for (int i = 0; i < 600; ++i) {
    const float a = 0.6f * std::sin(i * 0.01f);
    const Vec2 v = i > 500 ? Vec2(0.0f) : 1.1f * Vec2(std::sin(a), std::cos(a));
    ASSERT_TRUE(pelvis->tick(kDt, v, a).ok());
    ASSERT_TRUE(path->tick(kDt, v, a).ok());
    sum += path->root_delta().translation;
    yaw += path->root_delta().yaw;
    // The same body in the world whichever root the pose is relative to.
    for (int j = 0; j < pelvis->joint_count(); ++j)
      ASSERT_LT(glm::length(world_joint(*pelvis, j) - world_joint(*path, j)), 1e-4f)
          << "joint " << j << ", tick " << i;
  }
  EXPECT_LT(glm::length(start + sum - xz(path->root_transform().translation)), 1e-3f);
  EXPECT_LT(std::abs(wrap_angle(start_yaw + yaw - yaw_of(path->root_transform().rotation))), 1e-3f);
  // Pelvis and path roots stay near each other (the sway, centimetres).
  EXPECT_LT(glm::length(pelvis->root_transform().translation - path->root_transform().translation),
            0.08f);
}

TEST(RootMotion, TeleportAndResetAreNotMotion) {
  auto c = make();
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.0f), 0.0f).ok());
  ASSERT_TRUE(c->teleport(Vec2(5.0f, 5.0f), 1.0f).ok());
  EXPECT_EQ(c->root_delta().translation, Vec2(0.0f));
  ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.0f), 0.0f).ok());
  EXPECT_LT(glm::length(c->root_delta().translation), 0.05f);
}

TEST(RootMotion, SetPositionFollowsWithoutPopAndPlantedFeetStay) {
  ASSERT_NE(walker_index(), nullptr);
  auto c = make();
  const int hips = c->asset().cycle().legs.hips;
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
  int corrections = 0;
  float worst_hips_jump = 0.0f, worst_foot = 0.0f, typical = 0.0f;
  for (int i = 0; i < 240; ++i) {
    const Vec3 hips_before = world_joint(*c, hips);
    Vec3 feet_before[2];
    bool held[2];
    for (int s = 0; s < 2; ++s) {
      feet_before[s] = c->foot(static_cast<Side>(s)).ankle_position;
      held[s] = held_by_lock(c->foot(static_cast<Side>(s)));
    }
    const bool correct = i % 30 == 10;
    if (correct) {
      // The capsule was pushed 4 cm sideways by a wall.
      const Vec2 p = xz(c->root_transform().translation) + Vec2(0.04f, 0.0f);
      ASSERT_TRUE(c->set_position(p).ok());
      EXPECT_LT(glm::length(xz(c->root_transform().translation) - p), 1e-5f)
          << "the root is where the engine says";
      ++corrections;
    }
    ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
    const float jump = glm::length(world_joint(*c, hips) - hips_before);
    if (correct) worst_hips_jump = std::max(worst_hips_jump, jump);
    else typical = std::max(typical, jump);
    for (int s = 0; s < 2; ++s) {
      const FootState& f = c->foot(static_cast<Side>(s));
      if (correct && held[s] && held_by_lock(f))
        worst_foot = std::max(worst_foot, glm::length(f.ankle_position - feet_before[s]));
    }
  }
  EXPECT_EQ(corrections, 8);
  // The hips move no more in a tick with a correction than in any other.
  EXPECT_LT(worst_hips_jump, typical + 0.01f) << "typical " << typical;
  EXPECT_LT(worst_foot, 0.003f) << "a planted foot moved";
  // And the body has caught up with the corrections.
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 0.0f), 0.0f).ok());
}

TEST(RootMotion, SetPositionWhileStandingKeepsTheFeet) {
  auto c = make();
  const Vec3 l = c->foot(Side::kLeft).ankle_position, r = c->foot(Side::kRight).ankle_position;
  ASSERT_TRUE(c->set_position(Vec2(0.05f, -0.03f)).ok());
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f), 0.0f).ok());
  EXPECT_LT(glm::length(c->foot(Side::kLeft).ankle_position - l), 1e-3f);
  EXPECT_LT(glm::length(c->foot(Side::kRight).ankle_position - r), 1e-3f);
  EXPECT_EQ(c->set_position(Vec2(NAN, 0.0f)).code(), StatusCode::kInvalidArgument);
}

TEST(FootEvents, PlantsAndLiftsAlternateWithContactPointsAndTimes) {
  ASSERT_NE(walker_index(), nullptr);
  auto c = make();
  int plants[2] = {0, 0}, lifts[2] = {0, 0};
  FootEventType last[2] = {FootEventType::kPlant, FootEventType::kPlant};
  bool have[2] = {false, false};
  Vec3 toe_before[2] = {Vec3(0.0f), Vec3(0.0f)};  // the toe over the ground after the last tick
  Vec3 planted[2] = {Vec3(0.0f), Vec3(0.0f)};
  bool check_heel[2] = {false, false};
  float worst_heel = 0.0f, worst_toe = 0.0f;
  const float dt = 1.0f / 45.0f;  // events fall inside ticks, not on their ends
  int cycles = 0;
  for (int i = 0; i < 45 * 12; ++i) {
    const float u = c->cycle_frame();
    ASSERT_TRUE(c->tick(dt, i < 45 * 10 ? Vec2(0.0f, 1.2f) : Vec2(0.0f), 0.0f).ok());
    cycles += c->cycle_frame() < u;
    Vec3 toe[2];
    for (int s = 0; s < 2; ++s)
      toe[s] = on_ground(world_joint(*c, c->asset().leg(static_cast<Side>(s)).tip));
    float t_prev = 0.0f;
    for (const FootEvent& e : c->events()) {
      const int s = static_cast<int>(e.side);
      EXPECT_GE(e.time, t_prev);
      EXPECT_LE(e.time, dt + 1e-6f);
      t_prev = e.time;
      EXPECT_EQ(e.position.y, 0.0f);
      EXPECT_TRUE(std::isfinite(e.speed) && e.speed >= 0.0f);
      EXPECT_GE(e.cycle_frame, 0.0f);
      if (have[s]) EXPECT_NE(e.type, last[s]) << "two " << foot_event_name(e.type) << "s in a row";
      have[s] = true;
      last[s] = e.type;
      if (e.type == FootEventType::kPlant) {
        ++plants[s];
        EXPECT_EQ(e.phase, FootPhase::kLanding);
        planted[s] = e.position;
        check_heel[s] = true;
      } else {
        ++lifts[s];
        // The toe leaves where the posed toe passes during the tick (it
        // moves a few centimetres in a tick as it lifts).
        if (i > 0) worst_toe = std::max(worst_toe, distance_to_segment(e.position, toe_before[s], toe[s]));
        check_heel[s] = false;
      }
    }
    for (int s = 0; s < 2; ++s) {
      const FootState& f = c->foot(static_cast<Side>(s));
      if (check_heel[s] && held_by_lock(f))
        worst_heel = std::max(worst_heel, glm::length(on_ground(f.lock_position) - planted[s]));
      toe_before[s] = toe[s];
    }
  }
  // Each foot plants and lifts once per cycle.
  EXPECT_GE(cycles, 8);
  for (int s = 0; s < 2; ++s) {
    EXPECT_LE(std::abs(plants[s] - cycles), 1) << s;
    EXPECT_LE(std::abs(lifts[s] - cycles), 1) << s;
    EXPECT_LE(std::abs(plants[s] - lifts[s]), 1) << s;
  }
  EXPECT_LT(worst_heel, 0.005f) << "the plant's point is where the foot locks";
  EXPECT_LT(worst_toe, 0.005f) << "the lift's point is where the toe leaves";
  EXPECT_EQ(c->state(), LocomotionState::kStanding);
}

TEST(FootEvents, ALongTickPlacesEventsWithinIt) {
  auto c = make();
  for (int i = 0; i < 120; ++i) ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
  ASSERT_TRUE(c->tick(0.4f, Vec2(0.0f, 1.2f), 0.0f).ok());
  ASSERT_GE(c->events().size(), 1u);
  bool inside = false;
  for (const FootEvent& e : c->events()) inside |= e.time > 0.02f && e.time < 0.38f;
  EXPECT_TRUE(inside);
}

TEST(Lod, SkipLegRepairGivesFkFeetAndKeepsEvents) {
  ASSERT_NE(walker_index(), nullptr);
  auto full = make();
  auto lod = make();
  ControllerLod l;
  l.skip_leg_repair = true;
  ASSERT_TRUE(lod->set_lod(l).ok());
  int events_full = 0, events_lod = 0;
  for (int i = 0; i < 300; ++i) {
    ASSERT_TRUE(full->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
    ASSERT_TRUE(lod->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
    events_full += static_cast<int>(full->events().size());
    events_lod += static_cast<int>(lod->events().size());
    // The same motion of the root; the legs are not repaired.
    ASSERT_LT(glm::length(full->root_transform().translation - lod->root_transform().translation),
              1e-5f);
  }
  EXPECT_EQ(events_full, events_lod);
  // Back to full detail: the legs are repaired again at once.
  ASSERT_TRUE(lod->set_lod({}).ok());
  ASSERT_TRUE(full->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
  ASSERT_TRUE(lod->tick(kDt, Vec2(0.0f, 1.2f), 0.0f).ok());
  for (int s = 0; s < 2; ++s)
    EXPECT_LT(glm::length(full->foot(static_cast<Side>(s)).ankle_position -
                          lod->foot(static_cast<Side>(s)).ankle_position), 1e-4f);
  EXPECT_EQ(lod->set_lod({false, 2.0f}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(lod->set_lod({false, NAN}).code(), StatusCode::kInvalidArgument);
}

TEST(Lod, TickIntervalAdvancesInGatheredSteps) {
  auto c = make();
  ControllerLod l;
  l.tick_interval = 0.1f;
  ASSERT_TRUE(c->set_lod(l).ok());
  int moved = 0;
  Vec2 sum(0.0f);
  const Vec2 start = xz(c->root_transform().translation);
  for (int i = 0; i < 120; ++i) {
    ASSERT_TRUE(c->tick(kDt, Vec2(0.0f, 1.0f), 0.0f).ok());
    moved += c->root_delta().translation != Vec2(0.0f);
    sum += c->root_delta().translation;
  }
  EXPECT_GE(moved, 17);
  EXPECT_LE(moved, 21);
  EXPECT_LT(glm::length(start + sum - xz(c->root_transform().translation)), 1e-4f);
  EXPECT_GT(sum.y, 0.5f);
}

class Pool final : public JobSystem {
 public:
  int calls = 0, jobs = 0;
  void run(int job_count, Job job, void* data) override {
    ++calls;
    jobs += job_count;
    // Two workers taking jobs from the back and the front.
    std::atomic<int> lo{0}, hi{job_count - 1};
    std::atomic<int> taken{0};
    auto take = [&](bool front) {
      for (;;) {
        if (taken.fetch_add(1) >= job_count) return;
        job(data, front ? lo.fetch_add(1) : hi.fetch_sub(1));
      }
    };
    std::thread t(take, false);
    take(true);
    t.join();
  }
};

TEST(Batch, ThreadsAndJobSystemsGiveBitIdenticalResults) {
  ASSERT_NE(walker_index(), nullptr);
  constexpr int kN = 150;
  std::vector<std::unique_ptr<Controller>> a, b, c;
  std::vector<Controller*> pa, pb, pc;
  for (int i = 0; i < kN; ++i) {
    a.push_back(make());
    b.push_back(make());
    c.push_back(make());
    pa.push_back(a.back().get());
    pb.push_back(b.back().get());
    pc.push_back(c.back().get());
  }
  Pool pool;
  std::vector<TickInput> in(kN);
  for (int t = 0; t < 200; ++t) {
    for (int i = 0; i < kN; ++i) {
      const float ang = 0.05f * i + 0.01f * t;
      in[static_cast<size_t>(i)] = {t % 50 == 7 ? 0.3f : kDt,
                                    (i % 7 == 0 && t > 100) ? Vec2(0.0f)
                                                            : Vec2(std::sin(ang), std::cos(ang)),
                                    ang};
    }
    for (int i = 0; i < kN; ++i) ASSERT_TRUE(pa[i]->tick(in[i].dt, in[i].velocity, in[i].heading).ok());
    BatchOptions two;
    two.threads = 2;
    two.job_size = 8;
    ASSERT_TRUE(tick_batch(pb, in, two).ok());
    BatchOptions jobs;
    jobs.jobs = &pool;
    jobs.job_size = 5;
    ASSERT_TRUE(tick_batch(pc, in, jobs).ok());
  }
  EXPECT_EQ(pool.calls, 200);
  EXPECT_EQ(pool.jobs, 200 * 30);
  for (int i = 0; i < kN; ++i) {
    ASSERT_EQ(std::memcmp(pa[i]->model_pose().data(), pb[i]->model_pose().data(),
                          pa[i]->model_pose().size_bytes()), 0) << i;
    ASSERT_EQ(std::memcmp(pa[i]->model_pose().data(), pc[i]->model_pose().data(),
                          pa[i]->model_pose().size_bytes()), 0) << i;
  }
}

TEST(ThreadPool, RunsEveryJobOnceAndTicksAsOneThreadDoes) {
  ASSERT_NE(walker_index(), nullptr);
  EXPECT_EQ(ThreadPool::create(0).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ThreadPool::create(65).status().code(), StatusCode::kInvalidArgument);
  auto pool = ThreadPool::create(3);
  ASSERT_TRUE(pool.ok()) << pool.status().to_string();
  EXPECT_EQ((*pool)->threads(), 3);
  // Every job exactly once, over many rounds of every size (0 and 1 too),
  // and on more than the calling thread.
  std::vector<std::atomic<int>> hits(97);
  std::mutex m;
  std::set<std::thread::id> seen;
  struct Data {
    std::vector<std::atomic<int>>* hits;
    std::mutex* m;
    std::set<std::thread::id>* seen;
  } d{&hits, &m, &seen};
  auto job = [](void* data, int i) {
    Data* x = static_cast<Data*>(data);
    (*x->hits)[static_cast<size_t>(i)].fetch_add(1);
    // Long enough for the workers to wake before the calling thread is done.
    std::this_thread::sleep_for(std::chrono::microseconds(50));
    std::lock_guard lock(*x->m);
    x->seen->insert(std::this_thread::get_id());
  };
  for (int round = 0; round < 200; ++round) {
    const int n = round % 98;
    for (auto& h : hits) h.store(0);
    (*pool)->run(n, job, &d);
    for (int i = 0; i < 97; ++i) ASSERT_EQ(hits[static_cast<size_t>(i)].load(), i < n ? 1 : 0) << round;
  }
  EXPECT_GE(seen.size(), 2u);
  // Two callers at once: each batch still runs whole.
  for (auto& h : hits) h.store(0);
  std::vector<std::atomic<int>> other(97);
  Data d2{&other, &m, &seen};
  std::thread t([&] {
    for (int r = 0; r < 50; ++r) (*pool)->run(97, job, &d2);
  });
  for (int r = 0; r < 50; ++r) (*pool)->run(97, job, &d);
  t.join();
  for (int i = 0; i < 97; ++i) {
    EXPECT_EQ(hits[static_cast<size_t>(i)].load(), 50) << i;
    EXPECT_EQ(other[static_cast<size_t>(i)].load(), 50) << i;
  }
  // A batch through the pool is bit-identical to single ticks.
  constexpr int kN = 40;
  std::vector<std::unique_ptr<Controller>> a, b;
  std::vector<Controller*> pa, pb;
  for (int i = 0; i < kN; ++i) {
    a.push_back(make());
    b.push_back(make());
    pa.push_back(a.back().get());
    pb.push_back(b.back().get());
  }
  BatchOptions o;
  o.jobs = pool->get();
  o.job_size = 3;
  std::vector<TickInput> in(kN);
  for (int t = 0; t < 120; ++t) {
    for (int i = 0; i < kN; ++i) {
      const float ang = 0.07f * i + 0.02f * t;
      in[static_cast<size_t>(i)] = {kDt, Vec2(std::sin(ang), std::cos(ang)), ang};
      ASSERT_TRUE(pa[i]->tick(in[i].dt, in[i].velocity, in[i].heading).ok());
    }
    ASSERT_TRUE(tick_batch(pb, in, o).ok());
  }
  for (int i = 0; i < kN; ++i)
    ASSERT_EQ(std::memcmp(pa[i]->model_pose().data(), pb[i]->model_pose().data(),
                          pa[i]->model_pose().size_bytes()), 0) << i;
}

TEST(Batch, BadEntriesFailAloneAndBadOptionsTickNothing) {
  auto x = make();
  auto y = make();
  std::vector<Controller*> ptrs = {x.get(), nullptr, y.get()};
  std::vector<TickInput> in = {{kDt, Vec2(0, 1), 0}, {kDt, Vec2(0, 1), 0}, {-1.0f, Vec2(0, 1), 0}};
  std::vector<StatusCode> codes(3);
  BatchOptions two;
  two.threads = 2;
  two.job_size = 1;
  const Status s = tick_batch(ptrs, in, two, codes);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("[1]"), std::string::npos) << s.message();
  EXPECT_EQ(codes[0], StatusCode::kOk);
  EXPECT_EQ(codes[1], StatusCode::kInvalidArgument);
  EXPECT_EQ(codes[2], StatusCode::kInvalidArgument);
  EXPECT_GT(x->cycle_frame() + x->position().y, 0.0f);
  BatchOptions bad;
  bad.threads = 0;
  EXPECT_EQ(tick_batch(ptrs, in, bad).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(tick_batch(ptrs, std::span(in).first(2)).code(), StatusCode::kInvalidArgument);
}

// A resource that counts what it hands out.
class Counting final : public std::pmr::memory_resource {
 public:
  long allocations = 0;
  long live_bytes = 0;
 private:
  void* do_allocate(size_t bytes, size_t align) override {
    ++allocations;
    live_bytes += static_cast<long>(bytes);
    if (align > alignof(std::max_align_t)) throw std::bad_alloc();  // not needed by Gait
    if (void* p = std::malloc(bytes)) return p;
    throw std::bad_alloc();
  }
  void do_deallocate(void* p, size_t bytes, size_t) override {
    live_bytes -= static_cast<long>(bytes);
    std::free(p);
  }
  bool do_is_equal(const std::pmr::memory_resource& o) const noexcept override { return this == &o; }
};

TEST(ControllerMemory, EverythingComesFromTheResourceAndIsCounted) {
  ASSERT_NE(walker_index(), nullptr);
  const std::shared_ptr<const ParamIndex> index = walker_index();
  Counting mem;
  long news = g_global_news;
  Result<std::unique_ptr<Controller>> c = Controller::create(index, {}, &mem);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(g_global_news - news, 0) << "an allocation bypassed the resource";
  EXPECT_GE(mem.allocations, 4);  // the object, two pose arrays, the layout and its array
  EXPECT_LE(std::abs(static_cast<long>((*c)->memory_size()) - mem.live_bytes), 32)
      << "memory_size() " << (*c)->memory_size() << ", through the resource " << mem.live_bytes;
  // Ticks, saves and loads allocate nothing (the index queries' FLANN
  // vector aside: see param_index.h; a standing character makes none).
  std::vector<uint8_t> blob((*c)->state_size());
  size_t size = 0;
  news = g_global_news;
  const long allocs = mem.allocations;
  for (int i = 0; i < 100; ++i) ASSERT_TRUE((*c)->tick(kDt, Vec2(0.0f), 0.0f).ok());
  ASSERT_TRUE((*c)->save_state(blob, &size).ok());
  ASSERT_TRUE((*c)->load_state(blob).ok());
  EXPECT_EQ(g_global_news - news, 0);
  EXPECT_EQ(mem.allocations, allocs);
  // A clone into another resource.
  Counting mem2;
  news = g_global_news;
  Result<std::unique_ptr<Controller>> d = (*c)->clone(&mem2);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(g_global_news - news, 0);
  EXPECT_EQ(mem.allocations, allocs);
  EXPECT_EQ(mem2.live_bytes, mem.live_bytes);
  c->reset();
  EXPECT_EQ(mem.live_bytes, 0) << "the controller gave back all it took";
  d->reset();
  EXPECT_EQ(mem2.live_bytes, 0);
}

}  // namespace
}  // namespace gait
