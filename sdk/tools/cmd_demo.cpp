// gait demo: the main job on the built-in walker (or any file).
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "commands.h"

namespace gait::cli {

void add_demo(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("demo", "analyze the built-in walker (or a file) and print its phase table");
  auto opts = std::make_shared<SourceOptions>();
  opts->add_to(cmd);
  cmd->callback([opts, exit_code] {
    Result<LoadedSource> src = load_source(*opts);
    if (!src.ok()) {
      *exit_code = fail(src.status());
      return;
    }
    std::cout << "== analyze: " << src->character.source << "\n"
              << format_cycle_report(src->analysis);
  });
}

}  // namespace gait::cli
