// Benchmarks of the bake and the run time. Run with
// `cmake --build --preset default --target bench`; results go to
// build/default/bench/gait_bench.json.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "gait/offline/bake.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/runtime/controller.h"
#include "gait/runtime/param_index.h"
#include "gait/runtime/quality.h"

namespace gait {
namespace {

// The built-in walker, with extra joints (a chain under the head) to reach
// a given skeleton size; they ride along in every FK step. They hold their
// rest pose, so the controller samples them once (a joint whose local is the
// same in every frame); with `animate_extras` each sways a little every frame
// and is sampled every tick like the walker's own joints.
Cycle walker_cycle(int joints, bool animate_extras = false) {
  Character ch = builtin_character();
  const int base = ch.skeleton.joint_count();
  const int head = ch.skeleton.find("Head") >= 0 ? ch.skeleton.find("Head") : 0;
  std::vector<Transform> extra_rest;
  for (int k = base; k < joints; ++k) {
    ch.skeleton.names.push_back("Extra" + std::to_string(k));
    ch.skeleton.parents.push_back(k == base ? head : k - 1);
    Transform t;
    t.translation = Vec3(0.0f, 0.01f, 0.0f);
    ch.skeleton.rest.push_back(t);
  }
  if (joints > base) {
    Clip c = ch.clip;
    c.joint_count = joints;
    c.locals.clear();
    for (int f = 0; f < ch.clip.frame_count; ++f) {
      auto fr = ch.clip.frame(f);
      c.locals.insert(c.locals.end(), fr.begin(), fr.end());
      for (int k = base; k < joints; ++k) {
        Transform t = ch.skeleton.rest[k];
        if (animate_extras)
          t.rotation = glm::angleAxis(
              0.1f * std::sin(6.2831853f * f / ch.clip.frame_count + 0.5f * k), Vec3(1, 0, 0));
        c.locals.push_back(t);
      }
    }
    ch.clip = c;
  }
  Result<LegMap> legs = detect_leg_map(ch.skeleton);
  Result<CycleAnalysis> a = analyze_cycle(ch, *legs);
  return a->cycle;
}

const Cycle& cycle30() {
  static const Cycle c = walker_cycle(30);
  return c;
}

std::shared_ptr<const ParamIndex> index_for(const Cycle& c) {
  BakeOptions o;
  o.box.turn.count = 13;
  o.box.stride.count = 13;
  o.box.facing.count = 7;
  o.box.cadence.count = 6;
  Result<BakeResult> b = bake(c, o);
  return *ParamIndex::build(b->asset);
}

// The index of the 30-joint walker, shared by the benchmarks that tick it.
const std::shared_ptr<const ParamIndex>& index30() {
  static const std::shared_ptr<const ParamIndex> idx = index_for(cycle30());
  return idx;
}

void BM_Bake(benchmark::State& state) {
  const Cycle& c = cycle30();
  BakeOptions o;
  o.threads = static_cast<int>(state.range(0));
  o.box.refine_levels = 0;  // exactly the grid: 25 x 16 x 19 x 6 = 45,600 samples
  int samples = 0;
  for (auto _ : state) {
    Result<BakeResult> r = bake(c, o);
    samples += r->stats.samples;
    benchmark::DoNotOptimize(r->asset);
  }
  state.SetItemsProcessed(samples);
  state.counters["samples_per_s"] = benchmark::Counter(samples, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Bake)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

void BM_QualitySample(benchmark::State& state) {
  auto prep = *MotionAsset::prepare(cycle30(), {});
  float turn = 0.0f;
  for (auto _ : state) {
    turn = turn > 1.0f ? -1.0f : turn + 0.01f;
    benchmark::DoNotOptimize(evaluate_quality(*prep, {turn, 1.0f, 0.0f, 1.0f}));
  }
  // One sample simulates 2N corrected frames (plus the lock look-ups).
  state.counters["corrected_frames_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 2 * cycle30().frame_count,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_QualitySample);

// One character from standing, asked to walk a slow circle at 1.1 m/s.
void tick_circle(benchmark::State& state, const std::shared_ptr<const ParamIndex>& idx) {
  auto ctl = std::move(Controller::create(idx).value());
  float t = 0.0f;
  for (auto _ : state) {
    t += 1.0f / 60.0f;
    const Vec2 v(std::sin(0.3f * t), std::cos(0.3f * t));
    benchmark::DoNotOptimize(ctl->tick(1.0f / 60.0f, 1.1f * v, std::atan2(v.x, v.y)));
  }
  state.counters["joints"] = static_cast<double>(ctl->joint_count());
}

void BM_ControllerTick(benchmark::State& state) {
  static std::shared_ptr<const ParamIndex> idx65 = index_for(walker_cycle(65));
  tick_circle(state, state.range(0) == 30 ? index30() : idx65);
}
BENCHMARK(BM_ControllerTick)->Arg(30)->Arg(65);

// The same ticks, exactly 3,000 of them (50 s of walking), so that the
// instructions they run can be counted and compared across machines and
// changes: scripts/tick_instructions.sh (callgrind). Its time is one run,
// not a measurement; read BM_ControllerTick/30 for that.
void BM_ControllerTickFixed(benchmark::State& state) {
  tick_circle(state, index30());
}
BENCHMARK(BM_ControllerTickFixed)->Iterations(3000);

// The same tick with every extra joint animated (none is sampled only once).
void BM_ControllerTickAnimated(benchmark::State& state) {
  static std::shared_ptr<const ParamIndex> idx30 = index_for(walker_cycle(30, true));
  static std::shared_ptr<const ParamIndex> idx65 = index_for(walker_cycle(65, true));
  auto idx = state.range(0) == 30 ? idx30 : idx65;
  auto ctl = std::move(Controller::create(idx).value());
  float t = 0.0f;
  for (auto _ : state) {
    t += 1.0f / 60.0f;
    const Vec2 v(std::sin(0.3f * t), std::cos(0.3f * t));
    benchmark::DoNotOptimize(ctl->tick(1.0f / 60.0f, 1.1f * v, std::atan2(v.x, v.y)));
  }
  state.counters["joints"] = static_cast<double>(ctl->joint_count());
}
BENCHMARK(BM_ControllerTickAnimated)->Arg(30)->Arg(65);

void BM_ControllerBatch(benchmark::State& state) {
  const std::shared_ptr<const ParamIndex>& idx = index30();
  const int n = static_cast<int>(state.range(0));
  std::vector<std::unique_ptr<Controller>> ctls;
  for (int i = 0; i < n; ++i) ctls.push_back(std::move(Controller::create(idx).value()));
  float t = 0.0f;
  for (auto _ : state) {
    t += 1.0f / 60.0f;
    for (int i = 0; i < n; ++i) {
      const float a = 0.3f * t + 0.01f * i;
      const Vec2 v(std::sin(a), std::cos(a));
      benchmark::DoNotOptimize(ctls[i]->tick(1.0f / 60.0f, 1.1f * v, a));
    }
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["ns_per_character_tick"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * n,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ControllerBatch)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gait
