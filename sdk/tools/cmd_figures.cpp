// gait figures FILE|--builtin --out DIR [--no-foot-repair]
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "gait/offline/figures.h"

namespace gait::cli {

void add_figures(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand(
      "figures", "draw the concept figures of a cycle: phases, deformations, foot repair (PNG)");
  auto opts = std::make_shared<SourceOptions>();
  auto out = std::make_shared<std::string>();
  auto no_repair = std::make_shared<bool>(false);
  opts->add_to(cmd);
  cmd->add_option("--out", *out, "directory for phases.png, deformations.png, foot_repair.png")
      ->required();
  cmd->add_flag("--no-foot-repair", *no_repair, "skip foot_repair.png");
  cmd->callback([opts, out, no_repair, exit_code] {
    Result<LoadedSource> src = load_source(*opts);
    if (!src.ok()) {
      *exit_code = fail(src.status());
      return;
    }
    FigureOptions fo;
    fo.label = src->character.name + " (" + src->character.clip_name + ")";
    fo.foot_repair = !*no_repair;
    std::vector<std::string> written;
    if (Status st = write_figures(src->analysis.cycle, fo, *out, &written); !st.ok()) {
      *exit_code = fail(st);
      return;
    }
    for (const std::string& w : written) std::cout << "wrote " << w << "\n";
  });
}

}  // namespace gait::cli
