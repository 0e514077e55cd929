// Uses an installed Gait: analyze the built-in walker (gait::offline) and
// walk the analysed cycle's path with the runtime's deformation (gait::runtime).
// Exit code 0 only if every check holds; each failure says what was found.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gait/core/leg_map.h>
#include <gait/offline/builtin_walker.h>
#include <gait/offline/cycle_analysis.h>
#include <gait/offline/leg_map_detect.h>
#include <gait/offline/quality_report.h>  // includes <nlohmann/json.hpp>
#include <gait/runtime/cycle.h>
#include <gait/runtime/deformation.h>

namespace {

int fail(const char* what) {
  std::fprintf(stderr, "consumer_cpp: FAILED: %s\n", what);
  return 1;
}

char phase_letter(gait::FootPhase p) { return gait::foot_phase_name(p)[0]; }

}  // namespace

int main() {
  const gait::Character walker = gait::make_builtin_walker();
  gait::Result<gait::LegMap> legs = gait::detect_leg_map(walker.skeleton);
  if (!legs.ok()) return fail(legs.status().message().c_str());
  gait::Result<gait::CycleAnalysis> analysis = gait::analyze_cycle(walker, *legs);
  if (!analysis.ok()) return fail(analysis.status().message().c_str());
  const gait::Cycle& cycle = analysis->cycle;
  const int n = cycle.frame_count;
  std::printf("consumer_cpp: %s, %d joints, %d frames at %.1f fps, stride %.3f m\n",
              walker.name.c_str(), cycle.joint_count(), n, cycle.fps, cycle.cycle_length());
  if (n <= 0) return fail("the analysed cycle has no frames");
  if (static_cast<int>(cycle.root.size()) != n + 1) return fail("root has not N + 1 frames");
  std::printf("frame      x (m)      z (m)  yaw (rad)  L R\n");
  for (int i = 0; i <= n; ++i) {
    const gait::RootFrame& r = cycle.root[i];
    if (i < n) {
      std::printf("%5d %10.4f %10.4f %10.4f  %c %c\n", i, r.x, r.z, r.yaw,
                  phase_letter(cycle.phase(gait::Side::kLeft, i)),
                  phase_letter(cycle.phase(gait::Side::kRight, i)));
    } else {
      std::printf("%5d %10.4f %10.4f %10.4f  (next cycle)\n", i, r.x, r.z, r.yaw);
    }
  }

  // Runtime: one cycle along the neutral path ends one stride away; one cycle
  // with turn t ends with the heading grown by t.
  gait::PathState straight;
  gait::advance_path(cycle, gait::DeformParams{}, 0.0f, static_cast<float>(n), &straight);
  const float travelled = std::sqrt(straight.position.x * straight.position.x +
                                    straight.position.y * straight.position.y);
  std::printf("consumer_cpp: straight cycle travels %.4f m (stride %.4f m)\n", travelled,
              cycle.cycle_length());
  if (!(cycle.cycle_length() > 0.1f)) return fail("the stride is not positive");
  if (std::fabs(travelled - cycle.cycle_length()) > 0.01f * cycle.cycle_length())
    return fail("one neutral cycle does not travel one stride");

  gait::DeformParams turning;
  turning.turn = std::numbers::pi_v<float> / 4.0f;
  gait::PathState curved;
  gait::advance_path(cycle, turning, 0.0f, static_cast<float>(n), &curved);
  std::printf("consumer_cpp: turning cycle ends at heading %.4f rad (asked %.4f)\n",
              curved.heading, turning.turn);
  if (std::fabs(curved.heading - turning.turn) > 1e-4f)
    return fail("one turning cycle does not turn the path by its turn");

  std::printf("consumer_cpp: OK\n");
  return 0;
}
