// gait bake FILE|--builtin -o OUT.gait [--maps DIR] [--json [--json-samples]]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "gait/offline/asset_writer.h"
#include "gait/offline/bake.h"
#include "gait/offline/quality_report.h"

namespace gait::cli {

void BakeCliOptions::add_to(CLI::App* a) {
  app = a;
  a->add_option("--turn-range", turn, "turn per cycle, degrees: MIN MAX")
      ->expected(2)
      ->check(number_in(-360.0, 360.0));
  a->add_option("--stride-range", stride, "stride scale: MIN MAX")
      ->expected(2)
      ->check(number_in(0.0, 10.0));
  a->add_option("--facing-range", facing, "facing offset, degrees: MIN MAX")
      ->expected(2)
      ->check(number_in(-180.0, 180.0));
  a->add_option("--cadence-range", cadence, "cadence: MIN MAX")
      ->expected(2)
      ->check(number_in(0.0, 5.0, /*open_low=*/true));
  a->add_option("--grid", grid, "grid points per axis: TURN STRIDE FACING CADENCE")
      ->expected(4)
      ->check(integer_in(1, 10000));
  a->add_option("--refine", refine, "refinement passes near the valid boundary (0 = off)")
      ->check(integer_in(0, 8));
  a->add_option("--threads", threads, "worker threads (0 = all cores)")
      ->check(integer_in(0, max_bake_threads()));
}

std::string BakeCliOptions::check() const {
  const std::pair<const char*, const std::vector<float>*> ranges[] = {
      {"--turn-range", &turn}, {"--stride-range", &stride},
      {"--facing-range", &facing}, {"--cadence-range", &cadence}};
  for (const auto& [name, v] : ranges)
    if ((*v)[0] > (*v)[1]) {
      std::string typed;
      if (app)
        for (const std::string& s : app->get_option(name)->results()) typed += " " + s;
      return std::string(name) + typed + ": MIN is above MAX";
    }
  const long long count = 1LL * grid[0] * grid[1] * grid[2] * grid[3];
  if (count > 20'000'000)
    return "--grid " + std::to_string(grid[0]) + " " + std::to_string(grid[1]) + " " +
           std::to_string(grid[2]) + " " + std::to_string(grid[3]) + ": " +
           std::to_string(count) + " samples, more than a bake takes (20,000,000)";
  return {};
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

namespace {

// Why a bake of box `b` found no valid sample, and what to change: the
// neutral deformation (turn 0, stride 1, facing 0, cadence 1) keeps a walk
// cycle as it is and is valid unless the clip itself fails the limits, so
// first the ranges that leave it out, then the grid axes that step over it.
std::string zero_valid_advice(const ParamBox& b) {
  const float deg = kPi / 180.0f;
  struct Axis {
    const char* option;
    const ParamAxis* axis;
    float neutral, unit;
    const char* suffix;
    int grid_slot;
  };
  const Axis axes[] = {{"--turn-range", &b.turn, 0.0f, deg, " deg", 0},
                       {"--stride-range", &b.stride, 1.0f, 1.0f, "", 1},
                       {"--facing-range", &b.facing, 0.0f, deg, " deg", 2},
                       {"--cadence-range", &b.cadence, 1.0f, 1.0f, "", 3}};
  std::string widen, grid;
  char buf[160];
  for (const Axis& a : axes) {
    const ParamAxis& x = *a.axis;
    if (a.neutral < x.min || a.neutral > x.max) {
      std::snprintf(buf, sizeof buf, "%s%s %g %g%s (leaves out %g)", widen.empty() ? "" : ", ",
                    a.option, x.min / a.unit, x.max / a.unit, a.suffix, a.neutral / a.unit);
      widen += buf;
      continue;
    }
    bool hit = false;
    for (int i = 0; i < x.count && !hit; ++i)
      hit = std::abs(x.value(i) - a.neutral) <= 1e-4f * (1.0f + std::abs(x.max - x.min));
    if (!hit) {
      std::snprintf(buf, sizeof buf, "%s%s: %d points from %g to %g%s step over %g",
                    grid.empty() ? "" : "; ", a.option + 2, x.count, x.min / a.unit,
                    x.max / a.unit, a.suffix, a.neutral / a.unit);
      grid += buf;
    }
  }
  if (!widen.empty())
    return "widen " + widen +
           " to take in the clip's own motion (turn 0, stride 1, facing 0, cadence 1)";
  if (!grid.empty())
    return "the grid never samples the clip's own motion (turn 0, stride 1, facing 0, cadence "
           "1): " + grid + "; change --grid so a point lands there";
  return "even the clip's own motion fails the quality limits: check the leg map (--legs) and "
         "that the clip is a clean walk cycle (gait analyze)";
}

}  // namespace

Result<BakeOutput> run_bake(const CycleAnalysis& analysis, const BakeCliOptions& o,
                            bool progress) {
  BakeOptions bo;
  bo.box = o.box();
  bo.threads = o.threads;
  if (progress) bo.progress = terminal_progress_bar("bake");
  Result<BakeResult> r = bake(analysis.cycle, bo);
  if (!r.ok()) return r.status();
  BakeOutput out;
  out.result = std::move(r).value();
  const BakeStats& s = out.result.stats;
  if (s.valid == 0) {
    // An asset without a valid sample is useless (no controller can use
    // it): say which limits to widen instead of writing it.
    std::string why =
        "bake: none of the " + std::to_string(s.samples) + " samples is valid (IK " +
        std::to_string(s.discarded[static_cast<int>(DiscardReason::kIk)]) + ", continuity " +
        std::to_string(s.discarded[static_cast<int>(DiscardReason::kContinuity)]) +
        ", collision " + std::to_string(s.discarded[static_cast<int>(DiscardReason::kCollision)]) +
        " discarded); ";
    why += zero_valid_advice(bo.box);
    return Status{StatusCode::kUnsupported, why};
  }
  const MotionAsset& a = *out.result.asset;
  out.coverage = compute_coverage(a);
  return out;
}

nlohmann::ordered_json sample_json(const QualitySample& q) {
  nlohmann::ordered_json e;
  e["params"] = {q.params.turn, q.params.stride, q.params.facing, q.params.cadence};
  e["outcome"] = {q.outcome.speed_along, q.outcome.speed_across, q.outcome.turn_rate,
                  q.outcome.facing_offset};
  e["reason"] = discard_reason_name(q.reason);
  e["quality"] = q.quality;
  nlohmann::ordered_json t;
  for (int k = 0; k < kQualityTermCount; ++k)
    t[quality_term_name(static_cast<QualityTerm>(k))] =
        term_value(q.terms, static_cast<QualityTerm>(k));
  e["terms"] = t;
  e["ik_error_m"] = q.ik_error;
  e["ik_margin_m"] = q.ik_margin;
  e["planted_drift_m"] = q.planted_drift;
  e["joint_jump_rad"] = q.joint_jump;
  e["min_separation_m"] = q.min_separation;
  e["joint_speed_ratio"] = q.joint_speed_ratio;
  e["swing_speed_ratio"] = q.swing_speed_ratio;
  return e;
}

std::string bake_json(const BakeOutput& b, const std::vector<std::string>& maps, int indent,
                      bool with_samples) {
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
  // The backward walk: the same box on the cycle played in reverse.
  j["backward"] = {{"samples", s.backward_samples},
                   {"refined_samples", s.backward_refined_samples},
                   {"valid", s.backward_valid}};
  j["seconds"] = s.seconds;
  j["threads"] = s.threads;
  j["samples_per_second"] =
      s.seconds > 0 ? (s.samples + s.backward_samples) / s.seconds : 0.0;
  const SpeedRange& n = b.coverage.neutral_speed;
  j["speed_range_mps"] = n.any ? nlohmann::json::array({n.min_mps, n.max_mps})
                               : nlohmann::json::array();
  j["coverage"] = coverage_json(b.coverage);
  j["maps"] = maps;
  if (with_samples) {
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const QualitySample& q : b.result.asset->samples()) all.push_back(sample_json(q));
    j["samples_detail"] = all;
  }
  return j.dump(indent);
}

Status declare_maps(Outputs& outputs, const std::string& dir, const char* option,
                    std::vector<std::string>* paths) {
  GAIT_RETURN_IF_ERROR(outputs.add_folder(dir, option));
  for (const std::string& name : quality_map_names()) {
    const std::string p = (std::filesystem::path(dir) / (name + ".png")).string();
    GAIT_RETURN_IF_ERROR(outputs.add_file(p, ".png", option));
    paths->push_back(p);
  }
  return Status::Ok();
}

Status stage_maps(Outputs& outputs, const MotionAsset& asset,
                  const std::vector<std::string>& paths) {
  GAIT_RETURN_IF_ERROR(check_quality_grid(asset.box(), asset.samples()));
  const std::vector<MapImage> maps = render_quality_maps(asset.box(), asset.samples());
  if (maps.size() != paths.size())
    return {StatusCode::kInternal, "quality maps: " + std::to_string(maps.size()) +
                                       " rendered, " + std::to_string(paths.size()) + " expected"};
  for (size_t i = 0; i < maps.size(); ++i) {
    Result<std::vector<uint8_t>> png = encode_map_png(maps[i]);
    if (!png.ok()) return png.status();
    GAIT_RETURN_IF_ERROR(outputs.stage(paths[i], *png));
  }
  return Status::Ok();
}

void add_bake(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("bake", "bake the quality space of a cycle into a .gait asset");
  auto opts = std::make_shared<SourceOptions>();
  auto bopts = std::make_shared<BakeCliOptions>();
  auto out = std::make_shared<std::string>();
  auto maps = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto json_samples = std::make_shared<bool>(false);
  opts->add_to(cmd);
  bopts->add_to(cmd);
  cmd->add_option("-o,--output", *out, "output .gait asset")->required();
  cmd->add_option("--maps", *maps, "folder for the PNG maps of the quality space");
  CLI::Option* json_flag = cmd->add_flag("--json", *json, "print one JSON object");
  cmd->add_flag("--json-samples", *json_samples,
                "with --json: every sample's parameters, outcome, reason, quality, terms and "
                "measures as samples_detail")
      ->needs(json_flag);
  cmd->callback([=] {
    for (const std::string& e : {opts->check(false), bopts->check()})
      if (!e.empty()) {
        *exit_code = usage_error(e, "bake");
        return;
      }
    // Every output checked (and its temporary file made) before any work.
    Outputs outputs;
    outputs.add_input(opts->file);
    std::vector<std::string> map_paths;
    Status declared = outputs.add_file(*out, ".gait", "-o");
    if (declared.ok() && !maps->empty()) declared = declare_maps(outputs, *maps, "--maps", &map_paths);
    if (!declared.ok()) {
      *exit_code = fail(declared);
      return;
    }
    Result<LoadedSource> src = load_source(*opts);
    if (!src.ok()) {
      *exit_code = fail(src.status());
      return;
    }
    Result<BakeOutput> b = run_bake(src->analysis, *bopts, true);
    if (!b.ok()) {
      *exit_code = fail(b.status());
      return;
    }
    const MotionAsset& asset = *b->result.asset;
    Result<std::vector<uint8_t>> bytes = encode_motion_asset(asset, *out);
    Status st = bytes.ok() ? outputs.stage(*out, *bytes) : bytes.status();
    if (st.ok() && !map_paths.empty()) st = stage_maps(outputs, asset, map_paths);
    if (st.ok()) st = outputs.commit();
    if (!st.ok()) {
      *exit_code = fail(st);
      return;
    }
    if (*json) {
      std::cout << bake_json(*b, map_paths, 2, *json_samples) << "\n";
      return;
    }
    const BakeStats& s = b->result.stats;
    std::cout << "baked " << s.samples << " samples (" << s.grid_samples << " grid + "
              << s.refined_samples << " refined) in " << s.seconds << " s on " << s.threads
              << " threads\n"
              << coverage_table_markdown(b->coverage) << "wrote " << *out << "\n";
    for (const std::string& m : map_paths) std::cout << "wrote " << m << "\n";
  });
}

}  // namespace gait::cli
