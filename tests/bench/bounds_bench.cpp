// How the work on hostile inputs grows with their size: a path of many
// waypoints (PathFollower progress and the path-error measure: amortized
// O(1) and O(log n) per tick) and a glTF chain of many nodes (linear node
// checks). Run with `cmake --build --preset default --target bench`.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "gait/offline/gltf_importer.h"
#include "gait/offline/path_eval.h"
#include "gait/runtime/param_index.h"
#include "walker_fixture.h"

namespace gait {
namespace {

std::shared_ptr<const ParamIndex> small_walker_index() {
  static const std::shared_ptr<const ParamIndex> index = [] {
    return *ParamIndex::build(test::coarse_walker_asset());
  }();
  return index;
}

// A 10 m straight walk given by state.range(0) waypoints.
void BM_FollowStraight10m(benchmark::State& state) {
  PathSpec p;
  p.name = "straight";
  const int n = static_cast<int>(state.range(0));
  for (int i = 1; i <= n; ++i) p.waypoints.emplace_back(0.0f, 10.0f * i / n);
  for (auto _ : state) {
    Result<FollowResult> r = simulate_follow(small_walker_index(), p);
    benchmark::DoNotOptimize(r.ok());
    state.counters["ticks"] = r.ok() ? r->measures.ticks : 0;
  }
}
BENCHMARK(BM_FollowStraight10m)->Arg(1)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);

// A glTF of state.range(0) nodes in one chain, a two-joint skin at its end.
void BM_ImportNodeChain(benchmark::State& state) {
  const int nodes = static_cast<int>(state.range(0));
  std::string d = R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[)";
  for (int i = 0; i < nodes; ++i)
    d += (i ? "," : "") + (i + 1 < nodes ? "{\"children\":[" + std::to_string(i + 1) + "]}"
                                         : std::string("{}"));
  d += R"(],"skins":[{"joints":[)" + std::to_string(nodes - 2) + "," + std::to_string(nodes - 1) +
       R"(]}],"buffers":[{"byteLength":32,"uri":"data:application/octet-stream;base64,AAAAAAAAgD8AAIA/AACAPwAAgD8AAIA/AACAPwAAgD8="}],)"
       R"("bufferViews":[{"buffer":0,"byteLength":8},{"buffer":0,"byteOffset":8,"byteLength":24}],)"
       R"("accessors":[{"bufferView":0,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1]},)"
       R"({"bufferView":1,"componentType":5126,"count":2,"type":"VEC3"}],)"
       R"("animations":[{"samplers":[{"input":0,"output":1}],"channels":[{"sampler":0,"target":{"node":)" +
       std::to_string(nodes - 1) + R"(,"path":"scale"}}]}]})";
  const std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(d.data()), d.size());
  for (auto _ : state) benchmark::DoNotOptimize(parse_gltf(bytes, "chain.gltf").ok());
  state.SetComplexityN(nodes);
}
BENCHMARK(BM_ImportNodeChain)->Arg(1000)->Arg(8000)->Arg(64000)->Unit(benchmark::kMillisecond)->Complexity();

}  // namespace
}  // namespace gait
