// The `gait` subcommands; each registers itself on the app.
#pragma once

#include <CLI/CLI.hpp>

namespace gait::cli {

// Each add_* registers a subcommand; its callback stores the exit code.
void add_analyze(CLI::App& app, int* exit_code);
void add_export(CLI::App& app, int* exit_code);
void add_bake(CLI::App& app, int* exit_code);
void add_follow(CLI::App& app, int* exit_code);
void add_suite(CLI::App& app, int* exit_code);
void add_demo(CLI::App& app, int* exit_code);
void add_figures(CLI::App& app, int* exit_code);

}  // namespace gait::cli
