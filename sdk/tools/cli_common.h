// Options shared by the `gait` subcommands: where the walk cycle comes from.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "gait/core/status.h"
#include "gait/offline/character.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/bake.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/offline/path_eval.h"
#include "gait/offline/quality_report.h"

namespace gait::cli {

struct SourceOptions {
  std::string file;   // empty with --builtin
  bool builtin = false;
  std::string clip;   // glTF clip name
  int clip_index = -1;
  std::string legs;   // --legs override
  float scale = 0.0f; // BVH metres per unit, 0 = detect
  std::string up = "auto";
  std::string frames;  // --frames A:B, clip frames (inclusive); empty = all

  void add_to(CLI::App* app);
  bool use_builtin() const { return builtin || file.empty(); }
  // --frames as [first, last] (-1 = open end); {-1, -1} when not given.
  Result<std::pair<int, int>> frame_range() const;
};

struct LoadedSource {
  Character character;
  CycleAnalysis analysis;
};
// Imports the character and analyses its cycle (import_and_analyze()); the
// error, if any, is returned for the caller to print.
Result<LoadedSource> load_source(const SourceOptions& options);

// The parameter box of `gait bake` and `gait demo` (degrees on the command line).
struct BakeCliOptions {
  std::vector<float> turn{-180.0f, 180.0f};
  std::vector<float> stride{0.0f, 2.5f};
  std::vector<float> facing{-180.0f, 180.0f};
  std::vector<float> cadence{0.6f, 1.6f};
  std::vector<int> grid{25, 26, 19, 6};
  int refine = 1;
  int threads = 0;
  void add_to(CLI::App* app);
  ParamBox box() const;
};

struct BakeOutput {
  BakeResult result;
  Coverage coverage;
  std::vector<std::string> maps;
};
// Bakes, then writes the asset and the maps when their paths are not empty.
Result<BakeOutput> run_bake(const CycleAnalysis& analysis, const BakeCliOptions& options,
                            const std::string& asset_path, const std::string& maps_dir,
                            bool progress);
std::string bake_json(const BakeOutput& bake, int indent = 2);

// A .gait file is loaded; a clip (or the built-in walker) is analysed and
// baked with `bake_options`. `character` receives the imported character.
Result<std::shared_ptr<const MotionAsset>> load_or_bake(const SourceOptions& source,
                                                        const BakeCliOptions& bake_options,
                                                        std::optional<Character>* character);
// Writes a recorded follow as a .glb (with the source's mesh when known).
Status export_follow_motion(const MotionAsset& asset, const std::optional<Character>& source,
                            const FollowRecord& record, const std::string& path);

// Prints "gait: <status>" to stderr and returns the process exit code.
int fail(const Status& status);

}  // namespace gait::cli
