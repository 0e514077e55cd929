// The `gait` command-line program.
#include <CLI/CLI.hpp>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"gait: one walk cycle, steered anywhere with its feet planted"};
  app.require_subcommand(1);
  int exit_code = 0;
  gait::cli::add_analyze(app, &exit_code);
  gait::cli::add_export(app, &exit_code);
  gait::cli::add_bake(app, &exit_code);
  gait::cli::add_follow(app, &exit_code);
  gait::cli::add_suite(app, &exit_code);
  gait::cli::add_demo(app, &exit_code);
  gait::cli::add_figures(app, &exit_code);
  CLI11_PARSE(app, argc, argv);
  return exit_code;
}
