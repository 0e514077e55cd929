// Per-call cost of the two-bone IK job and of the leg capsule tests, the two
// inner loops of the quality bake (~100,000 simulations x 74 frames x 2 legs).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "gait/runtime/capsule.h"
#include "gait/runtime/two_bone_ik.h"

namespace gait {
namespace {

constexpr int kCases = 256;  // cycled through, so branches are not all alike

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (;;) {
    const Vec3 v(n(rng), n(rng), n(rng));
    const float len = glm::length(v);
    if (len > 1e-3f) return v / len;
  }
}

struct IkCase {
  Transform start, mid, end;
  Vec3 target, pole;
  Quat hips_rotation;
};

// Walk-like legs: bent 5-70 degrees, randomly oriented, targets within 0.2 m
// of the ankle (some beyond reach or in the soft band).
std::vector<IkCase> make_ik_cases() {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> bend(0.09f, 1.2f), r01(0.0f, 1.0f),
      ang(0.0f, 6.283f);
  std::vector<IkCase> cases(kCases);
  for (IkCase& c : cases) {
    const Quat q = glm::angleAxis(ang(rng), random_unit(rng));
    const float b = bend(rng);
    const Vec3 hip(r01(rng), 0.9f + 0.1f * r01(rng), r01(rng));
    const Vec3 knee = hip + q * Vec3(0.0f, -0.45f, 0.0f);
    const Vec3 ankle =
        knee + q * (0.43f * Vec3(0.0f, -std::cos(b), -std::sin(b)));
    c.start.translation = hip;
    c.start.rotation = q;
    c.mid.translation = knee;
    c.mid.rotation = q * glm::angleAxis(b, Vec3(1, 0, 0));
    c.end.translation = ankle;
    c.end.rotation = c.mid.rotation;
    c.target = ankle + random_unit(rng) * (0.2f * r01(rng));
    c.pole = knee + q * Vec3(0.0f, 0.0f, 0.3f);
    c.hips_rotation = glm::angleAxis(ang(rng), Vec3(0, 1, 0));
  }
  return cases;
}

void BM_TwoBoneIk(benchmark::State& state) {
  const std::vector<IkCase> cases = make_ik_cases();
  Quat cs, cm;
  float residual;
  bool reached;
  TwoBoneIkJob job;
  job.start_correction = &cs;
  job.mid_correction = &cm;
  job.residual = &residual;
  job.reached = &reached;
  size_t i = 0;
  for (auto _ : state) {
    const IkCase& c = cases[i++ & (kCases - 1)];
    job.start = c.start;
    job.mid = c.mid;
    job.end = c.end;
    job.target = c.target;
    job.pole = c.pole;
    const Status st = job.run();
    benchmark::DoNotOptimize(st.ok());
    benchmark::DoNotOptimize(cs);
    benchmark::DoNotOptimize(cm);
    benchmark::DoNotOptimize(residual);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TwoBoneIk);

// What a leg costs the controller per tick: the job, the local rotations and
// the kept foot orientation.
void BM_TwoBoneIkWithLocalRotations(benchmark::State& state) {
  const std::vector<IkCase> cases = make_ik_cases();
  Quat cs, cm;
  float residual;
  TwoBoneIkJob job;
  job.start_correction = &cs;
  job.mid_correction = &cm;
  job.residual = &residual;
  size_t i = 0;
  for (auto _ : state) {
    const IkCase& c = cases[i++ & (kCases - 1)];
    job.start = c.start;
    job.mid = c.mid;
    job.end = c.end;
    job.target = c.target;
    job.pole = c.pole;
    const Status st = job.run();
    const TwoBoneIkRotations r =
        two_bone_ik_rotations(cs, cm, c.hips_rotation, c.start.rotation,
                              c.start.rotation, c.mid.rotation);
    const Quat foot = local_rotation_for_model(r.mid_model, c.end.rotation);
    benchmark::DoNotOptimize(st.ok());
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(foot);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TwoBoneIkWithLocalRotations);

std::vector<Capsule> make_capsules() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f), r(0.03f, 0.08f);
  std::vector<Capsule> caps(2 * kCases);
  for (Capsule& c : caps) {
    c.a = Vec3(u(rng), 0.5f + u(rng), u(rng));
    c.b = c.a + 0.4f * random_unit(rng);
    c.radius = r(rng);
  }
  return caps;
}

void BM_CapsuleSeparation(benchmark::State& state) {
  const std::vector<Capsule> caps = make_capsules();
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = 2 * (i++ & (kCases - 1));
    benchmark::DoNotOptimize(capsule_separation(caps[k], caps[k + 1]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CapsuleSeparation);

// Three capsules per leg, left against right: 9 pairs per call.
void BM_LegCollision(benchmark::State& state) {
  const std::vector<Capsule> caps = make_capsules();
  float sep;
  int li, ri;
  LegCollisionJob job;
  job.min_separation = &sep;
  job.left_index = &li;
  job.right_index = &ri;
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = 6 * (i++ % (2 * kCases / 6));
    job.left = std::span<const Capsule>(caps.data() + k, 3);
    job.right = std::span<const Capsule>(caps.data() + k + 3, 3);
    const Status st = job.run();
    benchmark::DoNotOptimize(st.ok());
    benchmark::DoNotOptimize(sep);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LegCollision);

}  // namespace
}  // namespace gait

// gait_bench globs every file in tests/bench; the main is weak so another
// benchmark file (or benchmark_main) may provide it without a clash.
__attribute__((weak)) int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
