// gait analyze FILE|--builtin [--clip NAME] [--json]
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "commands.h"

namespace gait::cli {

void add_analyze(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("analyze", "analyze a walk cycle: root trajectory and foot phases");
  auto opts = std::make_shared<SourceOptions>();
  auto json = std::make_shared<bool>(false);
  opts->add_to(cmd);
  cmd->add_flag("--json", *json, "print one JSON object instead of the table");
  cmd->callback([opts, json, exit_code] {
    if (const std::string e = opts->check(false); !e.empty()) {
      *exit_code = usage_error(e, "analyze");
      return;
    }
    Result<LoadedSource> src = load_source(*opts);
    if (!src.ok()) {
      *exit_code = fail(src.status());
      return;
    }
    if (*json)
      std::cout << cycle_report_json(src->analysis.report) << "\n";
    else
      std::cout << src->character.source << " (" << src->character.clip_name << ")\n"
                << format_cycle_report(src->analysis);
  });
}

}  // namespace gait::cli
