// gait demo [FILE|--builtin] [--out DIR]: the main job. Analyze the cycle,
// bake its quality space (with a progress bar), walk a showcase path, and
// write everything into one folder.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "gait/offline/asset_writer.h"
#include "gait/offline/path_eval.h"
#include "gait/runtime/asset_file.h"

namespace gait::cli {

namespace {

// The demo's record of what it wrote into --out: "<name> <hash>" per line
// (asset_content_hash of the file's bytes, hex).
constexpr const char* kManifest = ".gait_demo";

std::string hash_hex(uint64_t hash) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

std::string file_hash(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::vector<uint8_t> b{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return in.bad() ? std::string() : hash_hex(asset_content_hash(b));
}

std::map<std::string, std::string> read_manifest(const std::filesystem::path& p) {
  std::map<std::string, std::string> m;
  std::ifstream in(p);
  std::string name, hash;
  while (in >> name >> hash) m[name] = hash;
  return m;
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
  auto force = std::make_shared<bool>(false);
  opts->add_to(cmd);
  bopts->add_to(cmd);
  cmd->add_option("--out", *out, "output folder (created)");
  cmd->add_flag("--force", *force, "replace the files of an earlier demo in --out");
  cmd->callback([=] {
    namespace fs = std::filesystem;
    for (const std::string& e : {opts->check(false), bopts->check()})
      if (!e.empty()) {
        *exit_code = usage_error(e, "demo");
        return;
      }
    auto run = [&]() -> Status {
      const fs::path dir(*out);
      auto in_dir = [&](const std::string& name) { return (dir / name).string(); };
      const std::string analysis_json = in_dir("analysis.json"), bake_json_path = in_dir("bake.json"),
                        asset_path = in_dir("asset.gait"), report_path = in_dir("follow_report.json"),
                        motion_path = in_dir("motion.glb");
      // A folder with a user's own files in it is not overwritten blindly:
      // only files the demo wrote there itself and that are unchanged since
      // (their hashes are in the folder's manifest) are replaced without
      // --force, so running the demo again just works.
      std::vector<std::string> names = {"analysis.json", "bake.json", "asset.gait",
                                        "follow_report.json", "motion.glb", kManifest};
      for (const std::string& m : quality_map_names()) names.push_back("maps/" + m + ".png");
      if (!*force) {
        const std::map<std::string, std::string> ours = read_manifest(dir / kManifest);
        std::string list;
        std::error_code ec;
        for (const std::string& n : names) {
          if (!fs::exists(fs::symlink_status(dir / n, ec))) continue;
          const auto it = ours.find(n);
          if (n == kManifest || (it != ours.end() && it->second == file_hash(dir / n))) continue;
          list += (list.empty() ? "" : ", ") + n;
        }
        if (!list.empty())
          return {StatusCode::kInvalidArgument,
                  "--out " + *out + ": holds files the demo did not write and would replace: " +
                      list + "; give --force to replace them, or another --out"};
      }
      Outputs outputs;
      outputs.add_input(opts->file);
      GAIT_RETURN_IF_ERROR(outputs.add_folder(*out, "--out"));
      std::vector<std::string> map_paths;
      for (const std::string& p : {analysis_json, bake_json_path, asset_path, report_path})
        GAIT_RETURN_IF_ERROR(outputs.add_file(p, fs::path(p).extension().string(), "--out"));
      GAIT_RETURN_IF_ERROR(outputs.add_file(motion_path, ".glb", "--out"));
      GAIT_RETURN_IF_ERROR(declare_maps(outputs, in_dir("maps"), "--out", &map_paths));
      const std::string manifest_path = in_dir(kManifest);
      GAIT_RETURN_IF_ERROR(outputs.add_file(manifest_path, "", "--out"));
      // 1. Analyze.
      Result<LoadedSource> src = load_source(*opts);
      if (!src.ok()) return src.status();
      std::cout << "== analyze: " << src->character.source << "\n"
                << format_cycle_report(src->analysis);
      GAIT_RETURN_IF_ERROR(outputs.stage(analysis_json, cycle_report_json(src->analysis.report) + "\n"));
      // 2. Bake.
      std::cout << "\n== bake\n";
      Result<BakeOutput> b = run_bake(src->analysis, *bopts, true);
      if (!b.ok()) return b.status();
      Result<std::vector<uint8_t>> asset_bytes = encode_motion_asset(*b->result.asset, asset_path);
      if (!asset_bytes.ok()) return asset_bytes.status();
      GAIT_RETURN_IF_ERROR(outputs.stage(asset_path, *asset_bytes));
      GAIT_RETURN_IF_ERROR(stage_maps(outputs, *b->result.asset, map_paths));
      GAIT_RETURN_IF_ERROR(outputs.stage(bake_json_path, bake_json(*b, map_paths) + "\n"));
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
      GAIT_RETURN_IF_ERROR(outputs.stage(report_path, report + "\n"));
      std::optional<Character> ch = src->character;
      Result<std::vector<uint8_t>> glb = encode_follow_motion(*b->result.asset, ch, g->record);
      if (!glb.ok()) return glb.status();
      GAIT_RETURN_IF_ERROR(outputs.stage(motion_path, *glb));
      std::string manifest;
      for (const std::string& n : names)
        if (n != kManifest)
          manifest += n + " " + hash_hex(outputs.staged_hash(in_dir(n))) + "\n";
      GAIT_RETURN_IF_ERROR(outputs.stage(manifest_path, manifest));
      GAIT_RETURN_IF_ERROR(outputs.commit());
      const FollowMeasures& m = g->measures;
      // 4. Summary.
      char line[512];
      std::cout << "\n== summary\n";
      std::snprintf(line, sizeof line,
                    "coverage: %.1f %% of %d samples valid (IK %d, continuity %d, collision %d); "
                    "straight-walk speed %.2f..%.2f m/s; walking backward %.1f %% of %d\n",
                    100.0 * st.valid / std::max(1, st.samples), st.samples,
                    st.discarded[static_cast<int>(DiscardReason::kIk)],
                    st.discarded[static_cast<int>(DiscardReason::kContinuity)],
                    st.discarded[static_cast<int>(DiscardReason::kCollision)],
                    b->coverage.neutral_speed.min_mps, b->coverage.neutral_speed.max_mps,
                    100.0 * st.backward_valid / std::max(1, st.backward_samples),
                    st.backward_samples);
      std::cout << line;
      std::snprintf(line, sizeof line,
                    "showcase path: arrived %s (final error %.3f m) in %.1f s; planted drift "
                    "%.3f mm (B0 %.1f mm, B1 %.1f mm); foot skate %.1f cm/s (B0 %.1f, B1 %.1f)\n",
                    m.arrived ? "yes" : "no", m.final_error_m, m.time_s, m.planted_drift_mm,
                    b0->measures.planted_drift_mm, b1->measures.planted_drift_mm,
                    m.foot_skate_cm_s, b0->measures.foot_skate_cm_s, b1->measures.foot_skate_cm_s);
      std::cout << line;
      std::snprintf(line, sizeof line,
                    "contacts: contact skate %.1f cm/s (B0 %.1f, B1 %.1f); joint speed peak "
                    "%.2fx the source's (B0 %.2fx), %d ticks above 1.5x (B0 %d); motion after "
                    "standing %.2f mm\n",
                    m.foot_skate_contact_cm_s, b0->measures.foot_skate_contact_cm_s,
                    b1->measures.foot_skate_contact_cm_s, m.joint_speed_peak_ratio,
                    b0->measures.joint_speed_peak_ratio, m.pop_ticks, b0->measures.pop_ticks,
                    m.standing_motion_mm);
      std::cout << line;
      std::snprintf(line, sizeof line,
                    "speed: bake %.0f samples/s on %d threads; follow %.0f ticks/s (with "
                    "measuring)\n",
                    st.seconds > 0 ? (st.samples + st.backward_samples) / st.seconds : 0.0, st.threads,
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
