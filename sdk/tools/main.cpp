// The `gait` command-line program.
#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "outputs.h"

int main(int argc, char** argv) {
  // Ctrl-C or a kill removes the temporary files of the outputs.
  gait::cli::install_signal_cleanup();
  CLI::App app{"gait: one walk cycle, steered anywhere with its feet planted"};
  app.set_version_flag("--version", std::string("gait ") + GAIT_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  gait::cli::add_analyze(app, &exit_code);
  gait::cli::add_export(app, &exit_code);
  gait::cli::add_bake(app, &exit_code);
  gait::cli::add_follow(app, &exit_code);
  gait::cli::add_suite(app, &exit_code);
  gait::cli::add_demo(app, &exit_code);
  gait::cli::add_figures(app, &exit_code);
  // A word that is not a command: named, with the commands there are
  // (CLI11 alone says "The following argument was not expected").
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->check_name(argv[1]);
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "gait: unknown command '" << argv[1] << "'; the commands are " << names
                << "\nrun 'gait --help' for what each does\n";
      return gait::cli::kExitUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const CLI::App* sub = nullptr;
    for (const CLI::App* s : app.get_subcommands()) sub = s;
    return gait::cli::usage_error(e.what(), sub ? sub->get_name() : "");
  }
  return exit_code;
}
