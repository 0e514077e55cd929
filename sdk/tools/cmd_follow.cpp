// gait follow ASSET|FILE|--builtin --path PATH.json [--report REPORT.json] [--export MOTION.glb]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "gait/offline/gltf_exporter.h"
#include "gait/offline/path_eval.h"
#include "gait/runtime/asset_file.h"

namespace gait::cli {

namespace {

// What --export records at most (s of motion): 36,000 frames at 60 Hz, some
// 40 MB of poses for a 30-joint skeleton.
constexpr float kMaxExportSeconds = 600.0f;

float path_length_from_origin(const PathSpec& p) {
  float l = 0.0f;
  Vec2 at(0.0f);
  for (const Vec2& w : p.waypoints) {
    l += glm::length(w - at);
    at = w;
  }
  return l;
}

// The fastest straight walk among the samples the index holds (m/s): body
// facing the path, no turn, no sidestep; 0 when there is none.
float fastest_straight_walk(const ParamIndex& index) {
  float fastest = 0.0f;
  for (int i = 0; i < index.size(); ++i) {
    const Outcome& o = index.asset().samples()[static_cast<size_t>(index.sample_of(i))].outcome;
    if (std::abs(o.turn_rate) <= 0.05f && std::abs(o.facing_offset) <= 0.05f &&
        std::abs(o.speed_across) <= 0.05f)
      fastest = std::max(fastest, o.speed_along);
  }
  return fastest;
}

}  // namespace

Result<std::shared_ptr<const MotionAsset>> load_or_bake(const SourceOptions& src,
                                                        const BakeCliOptions& bake_opts,
                                                        std::optional<Character>* character) {
  if (src.is_gait_asset()) return load_motion_asset(src.file);
  Result<LoadedSource> loaded = load_source(src);
  if (!loaded.ok()) return loaded.status();
  Result<BakeOutput> b = run_bake(loaded->analysis, bake_opts, true);
  if (!b.ok()) return b.status();
  if (character) *character = std::move(loaded->character);
  return b->result.asset;
}

Result<std::vector<uint8_t>> encode_follow_motion(const MotionAsset& asset,
                                                  const std::optional<Character>& source,
                                                  const FollowRecord& rec) {
  const Cycle& c = asset.cycle();
  Character out;
  out.name = "gait_follow";
  out.source = "<gait follow>";
  out.clip_name = "follow";
  out.skeleton = c.skeleton;
  if (source && source->mesh && source->skeleton.joint_count() == c.skeleton.joint_count())
    out.mesh = source->mesh;
  const int j = c.joint_count();
  const int frames = static_cast<int>(rec.root.size());
  if (frames == 0) return Status{StatusCode::kInvalidArgument, "nothing was recorded to export"};
  out.clip.fps = 1.0f / rec.dt;
  out.clip.frame_count = frames;
  out.clip.joint_count = j;
  out.clip.locals.assign(rec.local.begin(), rec.local.end());
  // The controller's locals are in root space: place the skeleton roots in
  // the world.
  for (int f = 0; f < frames; ++f)
    for (int k = 0; k < j; ++k)
      if (c.skeleton.parents[k] == kNoJoint)
        out.clip.locals[static_cast<size_t>(f) * j + k] =
            rec.root[f] * out.clip.locals[static_cast<size_t>(f) * j + k];
  return encode_glb(out);
}

void add_follow(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("follow", "walk a character along a path and measure it");
  auto opts = std::make_shared<SourceOptions>();
  auto bopts = std::make_shared<BakeCliOptions>();
  auto path = std::make_shared<std::string>();
  auto report = std::make_shared<std::string>();
  auto exp = std::make_shared<std::string>();
  auto min_quality = std::make_shared<float>(ParamIndexOptions{}.min_quality);
  auto max_time = std::make_shared<float>(0.0f);
  auto rate = std::make_shared<float>(60.0f);
  opts->add_to(cmd);
  cmd->add_option("--path", *path, "path JSON: {\"waypoints\": [[x, z], ...], \"speed\": m/s, \"facing\": null|rad}")
      ->required();
  cmd->add_option("--report", *report, "write the report JSON here");
  cmd->add_option("--export", *exp,
                  "write the synthesized motion as .glb (at most " +
                      std::to_string(static_cast<int>(kMaxExportSeconds)) + " s of it)");
  cmd->add_option("--min-quality", *min_quality,
                  "minimum quality of the deformations used (default 0: every valid sample)")
      ->check(number_in(0.0, 1.0));
  cmd->add_option("--max-time", *max_time,
                  "simulated seconds before giving up (default: 3 x length / speed + 8, at most " +
                      std::to_string(static_cast<int>(kMaxFollowTime)) + ")")
      ->check(number_in(0.0, kMaxFollowTime, /*open_low=*/true));
  cmd->add_option("--rate", *rate, "ticks per second of the walk and its measures (default 60)")
      ->check(number_in(10.0, 1000.0));
  auto mesh = std::make_shared<std::string>();
  cmd->add_option("--mesh", *mesh,
                  "with --export: take the skinned mesh from this glTF (the file the asset was "
                  "baked from); a .gait asset keeps no mesh");
  cmd->callback([=] {
    for (const std::string& e : {opts->check(true), bopts->check()})
      if (!e.empty()) {
        *exit_code = usage_error(e, "follow");
        return;
      }
    if (!mesh->empty() && exp->empty()) {
      *exit_code = usage_error("--mesh " + *mesh + " is for --export (the mesh of the motion it writes)",
                               "follow");
      return;
    }
    Outputs outputs;
    outputs.add_input(opts->file);
    outputs.add_input(*path);
    outputs.add_input(*mesh);
    Status declared = Status::Ok();
    if (!report->empty()) declared = outputs.add_file(*report, ".json", "--report");
    if (declared.ok() && !exp->empty()) declared = outputs.add_file(*exp, ".glb", "--export");
    if (!declared.ok()) {
      *exit_code = fail(declared);
      return;
    }
    Result<PathSpec> spec = load_path_json(*path);
    if (!spec.ok()) {
      *exit_code = fail(spec.status());
      return;
    }
    // --export keeps every tick's pose: bounded before any work.
    const float length = path_length_from_origin(*spec);
    if (!exp->empty() && length / spec->speed > kMaxExportSeconds) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "--export %s: the walk takes about %.0f s (%.0f m at %g m/s); --export records "
                    "at most %.0f s of motion: shorten the path or leave --export out",
                    exp->c_str(), length / spec->speed, length, spec->speed, kMaxExportSeconds);
      *exit_code = fail({StatusCode::kOutOfRange, msg});
      return;
    }
    std::optional<Character> character;
    Result<std::shared_ptr<const MotionAsset>> asset = load_or_bake(*opts, *bopts, &character);
    if (!asset.ok()) {
      *exit_code = fail(asset.status());
      return;
    }
    if (!mesh->empty()) {
      // The mesh's joint indices refer to its file's skeleton: it must be the
      // asset's, joint for joint.
      ImportOptions mo;
      mo.gltf.clip_name = opts->clip;
      mo.gltf.clip_index = opts->clip_index;
      Result<Character> m = import_character(*mesh, mo);
      if (!m.ok()) {
        *exit_code = fail(Status{m.status().code(), "--mesh: " + m.status().message()});
        return;
      }
      if (!m->mesh) {
        *exit_code = fail(Status{StatusCode::kNotFound, "--mesh " + *mesh + ": the file has no skinned mesh"});
        return;
      }
      if (m->skeleton.names != (*asset)->cycle().skeleton.names) {
        *exit_code = fail(Status{StatusCode::kInvalidArgument,
                                 "--mesh " + *mesh + ": its skeleton (" +
                                     std::to_string(m->skeleton.joint_count()) +
                                     " joints) is not the asset's (" +
                                     std::to_string((*asset)->cycle().skeleton.joint_count()) +
                                     " joints): give the file the asset was baked from"});
        return;
      }
      character = std::move(m).value();
    }
    if (!exp->empty() && !(character && character->mesh))
      std::cerr << "gait: note: " << *exp
                << " gets a skin and no mesh (viewers show nothing): a .gait asset keeps no "
                   "mesh; give --mesh FILE, the glTF the asset was baked from\n";
    ParamIndexOptions io;
    io.min_quality = *min_quality;
    Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(*asset, io);
    if (!index.ok()) {
      *exit_code = fail(index.status());
      return;
    }
    if (const float fastest = fastest_straight_walk(**index);
        fastest > 0.0f && spec->speed > fastest * 1.001f)
      std::fprintf(stderr,
                   "gait: note: %s: \"speed\" %g m/s is more than this asset walks straight (%.2f "
                   "m/s at --min-quality %g): the character walks at most that fast\n",
                   path->c_str(), spec->speed, fastest, *min_quality);
    FollowOptions fo;
    fo.dt = 1.0f / *rate;
    fo.max_time = *max_time;
    fo.record = !exp->empty();
    fo.record_max_time = kMaxExportSeconds;
    Result<FollowResult> g = simulate_follow(*index, *spec, fo);
    FollowOptions bo;
    bo.dt = fo.dt;
    bo.max_time = *max_time;
    bo.controller.mode = ControllerMode::kPlaybackNoRepair;
    Result<FollowResult> b0 = simulate_follow(*index, *spec, bo);
    bo.controller.mode = ControllerMode::kDeformNoRepair;
    Result<FollowResult> b1 = simulate_follow(*index, *spec, bo);
    for (const auto* r : {&g, &b0, &b1})
      if (!r->ok()) {
        *exit_code = fail(r->status());
        return;
      }
    const std::string json = follow_report_json(g->measures, &b0->measures, &b1->measures);
    Status st = Status::Ok();
    if (!report->empty()) st = outputs.stage(*report, json + "\n");
    if (st.ok() && !exp->empty()) {
      Result<std::vector<uint8_t>> glb = encode_follow_motion(**asset, character, g->record);
      st = glb.ok() ? outputs.stage(*exp, *glb) : glb.status();
      if (st.ok() && g->record.truncated)
        std::fprintf(stderr,
                     "gait: note: --export %s holds the first %.0f s of a %.0f s walk\n",
                     exp->c_str(), kMaxExportSeconds, g->measures.time_s);
    }
    if (st.ok()) st = outputs.commit();
    if (!st.ok()) {
      *exit_code = fail(st);
      return;
    }
    std::cout << json << "\n";
  });
}

}  // namespace gait::cli
