// gait export FILE|--builtin -o OUT.glb
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "gait/offline/gltf_exporter.h"

namespace gait::cli {

void add_export(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("export", "write a clip (default: the built-in walker) as .glb");
  auto opts = std::make_shared<SourceOptions>();
  auto out = std::make_shared<std::string>();
  opts->add_to(cmd);
  cmd->add_option("-o,--output", *out, "output .glb")->required();
  cmd->callback([opts, out, exit_code] {
    Character ch;
    if (opts->use_builtin()) {
      ch = builtin_character();
    } else {
      ImportOptions io;
      io.gltf.clip_name = opts->clip;
      io.gltf.clip_index = opts->clip_index;
      io.bvh.scale = opts->scale;
      Result<Character> r = import_character(opts->file, io);
      if (!r.ok()) {
        *exit_code = fail(r.status());
        return;
      }
      ch = std::move(r).value();
    }
    if (Status st = export_glb(ch, *out); !st.ok()) {
      *exit_code = fail(st);
      return;
    }
    std::cout << "wrote " << *out << " (" << ch.skeleton.joint_count() << " joints, "
              << ch.clip.frame_count << " frames)\n";
  });
}

}  // namespace gait::cli
