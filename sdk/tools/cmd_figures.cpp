// gait figures FILE|--builtin --out DIR [--no-foot-repair]
#include <filesystem>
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
    if (const std::string e = opts->check(false); !e.empty()) {
      *exit_code = usage_error(e, "figures");
      return;
    }
    FigureOptions fo;
    fo.foot_repair = !*no_repair;
    Outputs outputs;
    outputs.add_input(opts->file);
    std::vector<std::string> paths;
    Status st = outputs.add_folder(*out, "--out");
    for (const std::string& name : figure_names(fo)) {
      if (!st.ok()) break;
      paths.push_back((std::filesystem::path(*out) / (name + ".png")).string());
      st = outputs.add_file(paths.back(), ".png", "--out");
    }
    if (!st.ok()) {
      *exit_code = fail(st);
      return;
    }
    Result<LoadedSource> src = load_source(*opts);
    if (!src.ok()) {
      *exit_code = fail(src.status());
      return;
    }
    fo.label = src->character.name + " (" + src->character.clip_name + ")";
    Result<Figures> figs = render_figures(src->analysis.cycle, fo);
    if (!figs.ok()) {
      *exit_code = fail(figs.status());
      return;
    }
    const std::vector<const FigureImage*> images = figs->images();
    for (size_t i = 0; i < images.size() && i < paths.size() && st.ok(); ++i) {
      Result<std::vector<uint8_t>> png = encode_figure_png(*images[i]);
      st = png.ok() ? outputs.stage(paths[i], *png) : png.status();
    }
    if (st.ok()) st = outputs.commit();
    if (!st.ok()) {
      *exit_code = fail(st);
      return;
    }
    for (const std::string& w : paths) std::cout << "wrote " << w << "\n";
  });
}

}  // namespace gait::cli
