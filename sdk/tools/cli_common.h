// Options shared by the `gait` subcommands: where the walk cycle comes from.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "gait/core/status.h"
#include "gait/offline/character.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"

namespace gait::cli {

struct SourceOptions {
  std::string file;   // empty with --builtin
  bool builtin = false;
  std::string clip;   // glTF clip name
  int clip_index = -1;
  std::string legs;   // --legs override
  float scale = 0.0f; // BVH metres per unit, 0 = detect
  std::string up = "auto";

  void add_to(CLI::App* app);
  bool use_builtin() const { return builtin || file.empty(); }
};

// Imports the character and analyses its cycle; prints the error and
// returns false on failure.
struct LoadedSource {
  Character character;
  CycleAnalysis analysis;
};
Result<LoadedSource> load_source(const SourceOptions& options);

// Prints "gait: <status>" to stderr and returns the process exit code.
int fail(const Status& status);

}  // namespace gait::cli
