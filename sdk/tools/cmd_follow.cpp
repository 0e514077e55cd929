// gait follow ASSET|FILE|--builtin --path PATH.json [--report REPORT.json] [--export MOTION.glb]
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "gait/offline/gltf_exporter.h"
#include "gait/offline/path_eval.h"
#include "gait/runtime/asset_file.h"

namespace gait::cli {

Result<std::shared_ptr<const MotionAsset>> load_or_bake(const SourceOptions& src,
                                                        const BakeCliOptions& bake_opts,
                                                        std::optional<Character>* character) {
  if (!src.file.empty() && std::filesystem::path(src.file).extension() == ".gait")
    return load_motion_asset(src.file);
  Result<LoadedSource> loaded = load_source(src);
  if (!loaded.ok()) return loaded.status();
  Result<BakeOutput> b = run_bake(loaded->analysis, bake_opts, "", "", true);
  if (!b.ok()) return b.status();
  if (character) *character = std::move(loaded->character);
  return b->result.asset;
}

Status export_follow_motion(const MotionAsset& asset, const std::optional<Character>& source,
                            const FollowRecord& rec, const std::string& path) {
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
  if (frames == 0) return {StatusCode::kInvalidArgument, "nothing was recorded to export"};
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
  return export_glb(out, path);
}

void add_follow(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("follow", "walk a character along a path and measure it");
  auto opts = std::make_shared<SourceOptions>();
  auto bopts = std::make_shared<BakeCliOptions>();
  auto path = std::make_shared<std::string>();
  auto report = std::make_shared<std::string>();
  auto exp = std::make_shared<std::string>();
  auto min_quality = std::make_shared<float>(0.5f);
  opts->add_to(cmd);
  cmd->add_option("--path", *path, "path JSON: {\"waypoints\": [[x, z], ...], \"speed\": m/s, \"facing\": null|rad}")
      ->required();
  cmd->add_option("--report", *report, "write the report JSON here");
  cmd->add_option("--export", *exp, "write the synthesized motion as .glb");
  auto mesh = std::make_shared<std::string>();
  cmd->add_option("--mesh", *mesh,
                  "with --export: take the skinned mesh from this glTF (the file the asset was "
                  "baked from); a .gait asset keeps no mesh");
  cmd->add_option("--min-quality", *min_quality, "minimum quality of the deformations used");
  cmd->callback([=] {
    Result<PathSpec> spec = load_path_json(*path);
    if (!spec.ok()) {
      *exit_code = fail(spec.status());
      return;
    }
    std::optional<Character> character;
    Result<std::shared_ptr<const MotionAsset>> asset = load_or_bake(*opts, *bopts, &character);
    if (!asset.ok()) {
      *exit_code = fail(asset.status());
      return;
    }
    ParamIndexOptions io;
    io.min_quality = *min_quality;
    Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(*asset, io);
    if (!index.ok()) {
      *exit_code = fail(index.status());
      return;
    }
    FollowOptions fo;
    fo.record = !exp->empty();
    Result<FollowResult> g = simulate_follow(*index, *spec, fo);
    FollowOptions bo;
    bo.controller.mode = ControllerMode::kPlaybackNoRepair;
    Result<FollowResult> b0 = simulate_follow(*index, *spec, bo);
    bo.controller.mode = ControllerMode::kDeformNoRepair;
    Result<FollowResult> b1 = simulate_follow(*index, *spec, bo);
    for (const auto* r : {&g, &b0, &b1})
      if (!r->ok()) {
        *exit_code = fail(r->status());
        return;
      }
    const std::string json =
        follow_report_json(g->measures, &b0->measures, &b1->measures);
    if (!report->empty()) {
      std::ofstream f(*report);
      f << json << "\n";
      if (!f) {
        *exit_code = fail({StatusCode::kIoError, *report + ": cannot write the report"});
        return;
      }
    }
    if (!exp->empty() && !mesh->empty()) {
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
    if (!exp->empty()) {
      if (Status st = export_follow_motion(**asset, character, g->record, *exp); !st.ok()) {
        *exit_code = fail(st);
        return;
      }
    }
    std::cout << json << "\n";
  });
}

}  // namespace gait::cli
