// Cost per query of ParamIndex::find (FLANN k-d tree) against a full scan
// with the same scoring, over the size of a default bake: the default
// ParamBox grid (25 turns x 16 strides x 19 facings x 6 cadences = 45,600
// samples), their outcomes computed by outcome_of() for a 37-frame, 30 fps
// cycle walking 1.1 m/s along +Z (the shape of the built-in walker's cycle).
// Every sample is valid with a quality in [0.5, 1], so the tree and the scan
// both hold all 45,600 points. Queries: desired outcomes a controller asks
// for (see make_queries), and arbitrary ones.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "gait/runtime/param_index.h"
#include "synthetic_cycle.h"

namespace gait {
namespace {

constexpr int kFrames = 37;
constexpr int kQueries = 4096;  // cycled through

// Hips and two legs (upper/lower/foot/toe); each foot phase one circular run.
Cycle make_cycle() {
  Cycle c = test::two_leg_cycle(kFrames, 30.0f);
  const Skeleton& sk = c.skeleton;
  for (int f = 0; f < kFrames; ++f) {
    std::vector<Transform> pose = sk.rest;
    const float a = 2.0f * std::numbers::pi_v<float> * static_cast<float>(f) / kFrames;
    pose[1].rotation = glm::angleAxis(0.3f * std::sin(a), Vec3(1.0f, 0.0f, 0.0f));
    pose[5].rotation = glm::angleAxis(-0.3f * std::sin(a), Vec3(1.0f, 0.0f, 0.0f));
    c.locals.insert(c.locals.end(), pose.begin(), pose.end());
  }
  // 1.1 m/s: 0.0367 m per frame at 30 fps.
  for (int f = 0; f <= kFrames; ++f)
    c.root.push_back({0.0f, 1.1f / 30.0f * static_cast<float>(f), 0.0f});
  // 15 frames Flying, 4 Landing, 13 Supporting, 5 Departing; the left foot
  // half a cycle later.
  c.phases[static_cast<int>(Side::kRight)] = test::phase_runs(kFrames, 0, 15, 4, 13);
  c.phases[static_cast<int>(Side::kLeft)] = test::phase_runs(kFrames, -(kFrames / 2), 15, 4, 13);
  return c;
}

std::shared_ptr<const ParamIndex> make_index() {
  static const std::shared_ptr<const ParamIndex> index = [] {
    Cycle cycle = make_cycle();
    const ParamBox box;  // the default bake grid
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> quality(0.5f, 1.0f);
    std::vector<QualitySample> samples;
    samples.reserve(static_cast<size_t>(box.grid_count()));
    for (int it = 0; it < box.turn.count; ++it)
      for (int is = 0; is < box.stride.count; ++is)
        for (int ifc = 0; ifc < box.facing.count; ++ifc)
          for (int ic = 0; ic < box.cadence.count; ++ic) {
            QualitySample q;
            q.params = {box.turn.value(it), box.stride.value(is), box.facing.value(ifc),
                        box.cadence.value(ic)};
            q.outcome = outcome_of(cycle, q.params);
            q.quality = quality(rng);
            samples.push_back(q);
          }
    auto asset = MotionAsset::create(std::move(cycle), QualitySettings{}, box, std::move(samples));
    if (!asset.ok()) return std::shared_ptr<const ParamIndex>();
    auto built = ParamIndex::build(*asset);
    return built.ok() ? *built : std::shared_ptr<const ParamIndex>();
  }();
  return index;
}

// Arg 0, "controller": what Controller::update_target asks for, a speed of
// 0..2.5 m/s in the direction of travel with the body's facing offset from
// it (mostly small), so speed along/across follow from the facing:
// along = speed cos(facing), across = -speed sin(facing); turn rate +-2 rad/s.
// Arg 1, "arbitrary": the four components drawn independently (-0.5..2.5 m/s
// along, +-0.5 m/s across, +-2 rad/s, any facing), mostly far from every
// sample, which makes the k nearest far and the tree search wide: a bound on
// bad input, not the usual case.
std::vector<ParamQuery> make_queries(bool arbitrary) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> along(-0.5f, 2.5f), across(-0.5f, 0.5f),
      turn(-2.0f, 2.0f), facing(-std::numbers::pi_v<float>, std::numbers::pi_v<float>),
      speed(0.0f, 2.5f), u01(0.0f, 1.0f);
  std::normal_distribution<float> small_facing(0.0f, 0.5f);
  std::vector<ParamQuery> q(kQueries);
  for (ParamQuery& x : q) {
    if (arbitrary) {
      x.desired = {along(rng), across(rng), turn(rng), facing(rng)};
    } else {
      // One query in five strafes or walks backwards (any facing).
      const float f = u01(rng) < 0.2f ? facing(rng) : small_facing(rng);
      const float v = speed(rng);
      x.desired = {v * std::cos(f), -v * std::sin(f), turn(rng), f};
    }
  }
  return q;
}

template <bool kBruteForce>
void run_queries(benchmark::State& state) {
  const auto index = make_index();
  if (!index) {
    state.SkipWithError("could not build the synthetic asset or index");
    return;
  }
  const std::vector<ParamQuery> queries = make_queries(state.range(0) != 0);
  size_t i = 0;
  for (auto _ : state) {
    ParamMatch m;
    const ParamQuery& q = queries[i++ % queries.size()];
    const Status s = kBruteForce ? index->find_brute_force(q, &m) : index->find(q, &m);
    benchmark::DoNotOptimize(m);
    if (!s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
  }
  state.counters["points"] = index->size();
  state.SetItemsProcessed(state.iterations());
}

void BM_ParamIndexFind(benchmark::State& state) { run_queries<false>(state); }
void BM_ParamIndexBruteForce(benchmark::State& state) { run_queries<true>(state); }
BENCHMARK(BM_ParamIndexFind)->ArgName("arbitrary")->Arg(0)->Arg(1);
BENCHMARK(BM_ParamIndexBruteForce)->ArgName("arbitrary")->Arg(0)->Arg(1);

// Building the tree over the 45,600 samples (once per asset load).
void BM_ParamIndexBuild(benchmark::State& state) {
  const auto index = make_index();
  if (!index) {
    state.SkipWithError("could not build the synthetic asset or index");
    return;
  }
  for (auto _ : state) {
    auto built = ParamIndex::build(index->asset_ptr(), index->options());
    benchmark::DoNotOptimize(built);
  }
}
BENCHMARK(BM_ParamIndexBuild)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gait
