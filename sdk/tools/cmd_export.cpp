// gait export FILE|--builtin -o OUT.glb
#include <algorithm>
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
    if (const std::string e = opts->check(false); !e.empty()) {
      *exit_code = usage_error(e, "export");
      return;
    }
    Outputs outputs;
    outputs.add_input(opts->file);
    if (Status st = outputs.add_file(*out, ".glb", "-o"); !st.ok()) {
      *exit_code = fail(st);
      return;
    }
    Character ch;
    if (opts->use_builtin()) {
      ch = builtin_character();
    } else {
      Result<Character> r = import_character(opts->file, opts->import_options());
      if (!r.ok()) {
        *exit_code = fail(r.status());
        return;
      }
      ch = std::move(r).value();
    }
    Result<std::pair<int, int>> range = opts->frame_range();
    if (!range.ok()) {
      *exit_code = fail(range.status());
      return;
    }
    if (range->first >= 0 || range->second >= 0) {
      // --frames: export only that part of the clip.
      const int a = std::max(0, range->first);
      const int b = range->second < 0 ? ch.clip.frame_count - 1 : range->second;
      if (a >= ch.clip.frame_count || b >= ch.clip.frame_count) {
        *exit_code = fail(Status{StatusCode::kOutOfRange,
                                 "--frames " + opts->frames + " is outside the clip's frames 0.." +
                                     std::to_string(ch.clip.frame_count - 1)});
        return;
      }
      const auto j = static_cast<size_t>(ch.clip.joint_count);
      ch.clip.locals = std::vector<Transform>(ch.clip.locals.begin() + a * j,
                                              ch.clip.locals.begin() + (b + 1) * j);
      ch.clip.frame_count = b - a + 1;
    }
    Result<std::vector<uint8_t>> glb = encode_glb(ch);
    Status st = glb.ok() ? outputs.stage(*out, *glb) : glb.status();
    if (st.ok()) st = outputs.commit();
    if (!st.ok()) {
      *exit_code = fail(st);
      return;
    }
    std::cout << "wrote " << *out << " (" << ch.skeleton.joint_count() << " joints, "
              << ch.clip.frame_count << " frames)\n";
  });
}

}  // namespace gait::cli
