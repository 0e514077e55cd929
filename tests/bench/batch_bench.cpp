// Batches of characters: single ticks against tick_batch() on 1 and 2
// threads (started per call or kept in a ThreadPool), and what each level
// of detail costs. Judge the threads by the
// ratio of rates measured in one run: the machine's other load (CPU steal
// on a shared host) moves absolute times between runs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "gait/runtime/batch.h"
#include "gait/runtime/controller.h"
#include "walker_fixture.h"

namespace gait {
namespace {

const std::shared_ptr<const ParamIndex>& walker_index() {
  static const std::shared_ptr<const ParamIndex> idx =
      *ParamIndex::build(test::small_walker_asset());
  return idx;
}

struct Crowd {
  std::vector<std::unique_ptr<Controller>> owned;
  std::vector<Controller*> ptrs;
  std::vector<TickInput> inputs;
  float t = 0.0f;
  Crowd(int n, const ControllerLod& lod) {
    for (int i = 0; i < n; ++i) {
      owned.push_back(std::move(Controller::create(walker_index()).value()));
      (void)owned.back()->set_lod(lod);
      ptrs.push_back(owned.back().get());
    }
    inputs.resize(static_cast<size_t>(n));
  }
  // Every character walks its own slow circle at 1.1 m/s.
  void commands() {
    t += 1.0f / 60.0f;
    for (size_t i = 0; i < inputs.size(); ++i) {
      const float a = 0.3f * t + 0.01f * static_cast<float>(i);
      inputs[i] = {1.0f / 60.0f, 1.1f * Vec2(std::sin(a), std::cos(a)), a};
    }
  }
};

void report(benchmark::State& state, int n) {
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["ns_per_character_tick"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * n,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// threads 0: one tick() per character; 1, 2: tick_batch() on that many
// threads, started for each call (pool 0) or kept in a ThreadPool (pool 1).
// The 2-thread speed-up is the ratio of rates within one run: run with
// --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true so
// that the machine's other load falls on every variant alike.
void BM_Crowd(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const bool pooled = state.range(2) != 0;
  Crowd crowd(n, {});
  BatchOptions o;
  o.threads = std::max(threads, 1);
  std::unique_ptr<ThreadPool> pool;
  if (pooled) {
    pool = std::move(ThreadPool::create(o.threads).value());
    o.jobs = pool.get();
  }
  for (int warm = 0; warm < 60; ++warm) {
    crowd.commands();
    (void)tick_batch(crowd.ptrs, crowd.inputs, o);
  }
  for (auto _ : state) {
    crowd.commands();
    if (threads == 0) {
      for (size_t i = 0; i < crowd.ptrs.size(); ++i)
        benchmark::DoNotOptimize(crowd.ptrs[i]->tick(crowd.inputs[i].dt, crowd.inputs[i].velocity,
                                                     crowd.inputs[i].heading));
    } else {
      benchmark::DoNotOptimize(tick_batch(crowd.ptrs, crowd.inputs, o));
    }
  }
  report(state, n);
}
BENCHMARK(BM_Crowd)
    ->ArgNames({"characters", "threads", "pool"})
    ->Args({10000, 0, 0})
    ->Args({10000, 1, 0})
    ->Args({10000, 2, 0})
    ->Args({10000, 2, 1})
    ->Args({200, 1, 0})
    ->Args({200, 2, 0})
    ->Args({200, 2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The levels of detail on one thread: 0 full, 1 no leg repair, 2 ticked
// every 0.1 s (6 calls in 60 gather), 3 both.
void BM_CrowdLod(benchmark::State& state) {
  const int n = 10000;
  const int level = static_cast<int>(state.range(0));
  ControllerLod lod;
  lod.skip_leg_repair = level == 1 || level == 3;
  lod.tick_interval = level >= 2 ? 0.1f : 0.0f;
  Crowd crowd(n, lod);
  for (int warm = 0; warm < 60; ++warm) {
    crowd.commands();
    (void)tick_batch(crowd.ptrs, crowd.inputs);
  }
  for (auto _ : state) {
    crowd.commands();
    benchmark::DoNotOptimize(tick_batch(crowd.ptrs, crowd.inputs));
  }
  report(state, n);
}
BENCHMARK(BM_CrowdLod)->ArgName("lod")->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace gait
