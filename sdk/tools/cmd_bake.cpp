// gait bake FILE|--builtin -o OUT.gait [--maps DIR] [--json]
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "gait/offline/asset_writer.h"
#include "gait/offline/bake.h"
#include "gait/offline/quality_report.h"

namespace gait::cli {

void BakeCliOptions::add_to(CLI::App* app) {
  app->add_option("--turn-range", turn, "turn per cycle, degrees: MIN MAX")->expected(2);
  app->add_option("--stride-range", stride, "stride scale: MIN MAX")->expected(2);
  app->add_option("--facing-range", facing, "facing offset, degrees: MIN MAX")->expected(2);
  app->add_option("--cadence-range", cadence, "cadence: MIN MAX")->expected(2);
  app->add_option("--grid", grid, "grid points per axis: TURN STRIDE FACING CADENCE")->expected(4);
  app->add_option("--refine", refine, "refinement passes near the valid boundary (0 = off)");
  app->add_option("--threads", threads, "worker threads (0 = all cores)");
}

ParamBox BakeCliOptions::box() const {
  ParamBox b;
  const float deg = kPi / 180.0f;
  b.turn = {turn[0] * deg, turn[1] * deg, grid[0]};
  b.stride = {stride[0], stride[1], grid[1]};
  b.facing = {facing[0] * deg, facing[1] * deg, grid[2]};
  b.cadence = {cadence[0], cadence[1], grid[3]};
  b.refine_levels = refine;
  return b;
}

Result<BakeOutput> run_bake(const CycleAnalysis& analysis, const BakeCliOptions& o,
                            const std::string& asset_path, const std::string& maps_dir,
                            bool progress) {
  BakeOptions bo;
  bo.box = o.box();
  bo.threads = o.threads;
  if (progress) bo.progress = terminal_progress_bar("bake");
  Result<BakeResult> r = bake(analysis.cycle, bo);
  if (!r.ok()) return r.status();
  BakeOutput out;
  out.result = std::move(r).value();
  const MotionAsset& a = *out.result.asset;
  out.coverage = compute_coverage(a);
  if (!asset_path.empty()) GAIT_RETURN_IF_ERROR(write_motion_asset(a, asset_path));
  if (!maps_dir.empty())
    GAIT_RETURN_IF_ERROR(write_quality_maps(a.box(), a.samples(), maps_dir, &out.maps));
  return out;
}

std::string bake_json(const BakeOutput& b, int indent) {
  const BakeStats& s = b.result.stats;
  nlohmann::ordered_json j;
  j["samples"] = s.samples;
  j["grid_samples"] = s.grid_samples;
  j["refined_samples"] = s.refined_samples;
  j["valid"] = s.valid;
  j["valid_fraction"] = s.samples ? static_cast<double>(s.valid) / s.samples : 0.0;
  j["discarded"] = {{"ik", s.discarded[static_cast<int>(DiscardReason::kIk)]},
                    {"continuity", s.discarded[static_cast<int>(DiscardReason::kContinuity)]},
                    {"collision", s.discarded[static_cast<int>(DiscardReason::kCollision)]}};
  j["seconds"] = s.seconds;
  j["threads"] = s.threads;
  j["samples_per_second"] = s.seconds > 0 ? s.samples / s.seconds : 0.0;
  const SpeedRange& n = b.coverage.neutral_speed;
  j["speed_range_mps"] = n.any ? nlohmann::json::array({n.min_mps, n.max_mps})
                               : nlohmann::json::array();
  j["coverage"] = coverage_json(b.coverage);
  j["maps"] = b.maps;
  return j.dump(indent);
}

void add_bake(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("bake", "bake the quality space of a cycle into a .gait asset");
  auto opts = std::make_shared<SourceOptions>();
  auto bopts = std::make_shared<BakeCliOptions>();
  auto out = std::make_shared<std::string>();
  auto maps = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  opts->add_to(cmd);
  bopts->add_to(cmd);
  cmd->add_option("-o,--output", *out, "output .gait asset")->required();
  cmd->add_option("--maps", *maps, "folder for the PNG maps of the quality space");
  cmd->add_flag("--json", *json, "print one JSON object");
  cmd->callback([=] {
    Result<LoadedSource> src = load_source(*opts);
    if (!src.ok()) {
      *exit_code = fail(src.status());
      return;
    }
    Result<BakeOutput> b = run_bake(src->analysis, *bopts, *out, *maps, true);
    if (!b.ok()) {
      *exit_code = fail(b.status());
      return;
    }
    if (*json) {
      std::cout << bake_json(*b) << "\n";
      return;
    }
    const BakeStats& s = b->result.stats;
    std::cout << "baked " << s.samples << " samples (" << s.grid_samples << " grid + "
              << s.refined_samples << " refined) in " << s.seconds << " s on " << s.threads
              << " threads\n"
              << coverage_table_markdown(b->coverage) << "wrote " << *out << "\n";
    for (const std::string& m : b->maps) std::cout << "wrote " << m << "\n";
  });
}

}  // namespace gait::cli
