// gait demo [FILE|--builtin] [--out DIR]: the main job. Analyze the cycle,
// bake its quality space (with a progress bar), walk a showcase path, and
// write everything into one folder.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "gait/offline/asset_writer.h"
#include "gait/offline/path_eval.h"

namespace gait::cli {

namespace {

Status write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text << "\n";
  if (!f) return {StatusCode::kIoError, p.string() + ": cannot write"};
  return Status::Ok();
}

// A route with a corner, a curve and a turn back, ending near the start.
PathSpec showcase_path() {
  PathSpec p;
  p.name = "showcase";
  p.waypoints = {{0.0f, 4.0f}, {2.5f, 6.5f}, {5.0f, 5.0f}, {5.0f, 1.5f}, {2.0f, 0.0f}};
  p.speed = 1.2f;
  return p;
}

}  // namespace

void add_demo(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand(
      "demo", "the main job: analyze, bake and walk the built-in walker (or a file)");
  auto opts = std::make_shared<SourceOptions>();
  auto bopts = std::make_shared<BakeCliOptions>();
  auto out = std::make_shared<std::string>("gait_demo_out");
  opts->add_to(cmd);
  cmd->add_option("--out", *out, "output folder (created)");
  cmd->callback([=] {
    namespace fs = std::filesystem;
    auto run = [&]() -> Status {
      const fs::path dir(*out);
      std::error_code ec;
      fs::create_directories(dir / "maps", ec);
      if (ec) return {StatusCode::kIoError, dir.string() + ": " + ec.message()};
      // 1. Analyze.
      Result<LoadedSource> src = load_source(*opts);
      if (!src.ok()) return src.status();
      std::cout << "== analyze: " << src->character.source << "\n"
                << format_cycle_report(src->analysis);
      GAIT_RETURN_IF_ERROR(write_text(dir / "analysis.json", cycle_report_json(src->analysis.report)));
      // 2. Bake.
      std::cout << "\n== bake\n";
      Result<BakeOutput> b = run_bake(src->analysis, *bopts, (dir / "asset.gait").string(),
                                      (dir / "maps").string(), true);
      if (!b.ok()) return b.status();
      GAIT_RETURN_IF_ERROR(write_text(dir / "bake.json", bake_json(*b)));
      const BakeStats& st = b->result.stats;
      std::cout << coverage_table_markdown(b->coverage);
      // 3. Follow a showcase path, with the baselines.
      std::cout << "\n== follow: showcase path\n";
      Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(b->result.asset);
      if (!index.ok()) return index.status();
      const PathSpec path = showcase_path();
      FollowOptions fo;
      fo.record = true;
      const auto t0 = std::chrono::steady_clock::now();
      Result<FollowResult> g = simulate_follow(*index, path, fo);
      const double follow_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      FollowOptions bo;
      bo.controller.mode = ControllerMode::kPlaybackNoRepair;
      Result<FollowResult> b0 = simulate_follow(*index, path, bo);
      bo.controller.mode = ControllerMode::kDeformNoRepair;
      Result<FollowResult> b1 = simulate_follow(*index, path, bo);
      for (const auto* r : {&g, &b0, &b1})
        if (!r->ok()) return r->status();
      const std::string report = follow_report_json(g->measures, &b0->measures, &b1->measures);
      GAIT_RETURN_IF_ERROR(write_text(dir / "follow_report.json", report));
      std::optional<Character> ch = src->character;
      GAIT_RETURN_IF_ERROR(export_follow_motion(*b->result.asset, ch, g->record,
                                                (dir / "motion.glb").string()));
      const FollowMeasures& m = g->measures;
      // 4. Summary.
      char line[512];
      std::cout << "\n== summary\n";
      std::snprintf(line, sizeof line,
                    "coverage: %.1f %% of %d samples valid (IK %d, continuity %d, collision %d); "
                    "straight-walk speed %.2f..%.2f m/s\n",
                    100.0 * st.valid / std::max(1, st.samples), st.samples,
                    st.discarded[static_cast<int>(DiscardReason::kIk)],
                    st.discarded[static_cast<int>(DiscardReason::kContinuity)],
                    st.discarded[static_cast<int>(DiscardReason::kCollision)],
                    b->coverage.neutral_speed.min_mps, b->coverage.neutral_speed.max_mps);
      std::cout << line;
      std::snprintf(line, sizeof line,
                    "showcase path: arrived %s (final error %.3f m) in %.1f s; planted drift "
                    "%.3f mm (B0 %.1f mm, B1 %.1f mm); foot skate %.1f cm/s (B0 %.1f, B1 %.1f)\n",
                    m.arrived ? "yes" : "no", m.final_error_m, m.time_s, m.planted_drift_mm,
                    b0->measures.planted_drift_mm, b1->measures.planted_drift_mm,
                    m.foot_skate_cm_s, b0->measures.foot_skate_cm_s, b1->measures.foot_skate_cm_s);
      std::cout << line;
      std::snprintf(line, sizeof line,
                    "speed: bake %.0f samples/s on %d threads; follow %.0f ticks/s (with "
                    "measuring)\n",
                    st.seconds > 0 ? st.samples / st.seconds : 0.0, st.threads,
                    follow_s > 0 ? m.ticks / follow_s : 0.0);
      std::cout << line;
      std::cout << "files in " << fs::absolute(dir).string()
                << ": analysis.json bake.json asset.gait maps/*.png follow_report.json "
                   "motion.glb\n";
      return Status::Ok();
    };
    if (Status st = run(); !st.ok()) *exit_code = fail(st);
  });
}

}  // namespace gait::cli
