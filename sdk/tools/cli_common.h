// Options shared by the `gait` subcommands: where the walk cycle comes from,
// the bake box, option checks and exit codes.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "gait/core/status.h"
#include "gait/offline/bake.h"
#include "gait/offline/character.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/offline/path_eval.h"
#include "gait/offline/quality_report.h"
#include "outputs.h"

namespace gait::cli {

// Exit codes (docs/command-line.md): 0 done; 1 the work failed (a file that
// cannot be read or written, a clip Gait cannot use, ...); 2 the command
// line is wrong (unknown command or option, a missing or malformed value, a
// value outside its range, options that do not go together).
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

// A command-line mistake found in a callback: printed as
// "gait: <message>" with a pointer to --help; returns kExitUsage.
int usage_error(const std::string& message, const std::string& command);

// Prints "gait: <status>" to stderr and returns kExitFailure.
int fail(const Status& status);

// Validators that name the value as typed: a finite number in [lo, hi]
// (lo excluded when `open_low`), an integer in [lo, hi].
CLI::Validator number_in(double lo, double hi, bool open_low = false);
CLI::Validator integer_in(long long lo, long long hi);

struct SourceOptions {
  std::string file;   // empty with --builtin
  bool builtin = false;
  std::string clip;   // glTF clip name
  int clip_index = -1;
  std::string legs;   // --legs override
  float scale = 0.0f; // BVH metres per unit, 0 = detect
  std::string up = "auto";
  std::string frames;  // --frames A:B, clip frames (inclusive); empty = all
  CLI::App* app = nullptr;

  void add_to(CLI::App* app);
  bool use_builtin() const { return builtin || file.empty(); }
  bool is_gait_asset() const;  // a .gait file (any case)
  // --frames as [first, last] (-1 = open end); {-1, -1} when not given.
  Result<std::pair<int, int>> frame_range() const;
  // The options that do not go together (a file and --builtin; --clip for
  // a BVH or the walker; --scale or --up for a glTF or the walker; --legs
  // or --frames for a .gait asset; a bad --frames or --legs), before any
  // work: the message for usage_error(), or empty. `assets` says whether a
  // .gait file is accepted.
  std::string check(bool assets) const;
  ImportOptions import_options() const;
};

struct LoadedSource {
  Character character;
  CycleAnalysis analysis;
};
// Imports the character and analyses its cycle (import_and_analyze()); the
// error, if any, is returned for the caller to print.
Result<LoadedSource> load_source(const SourceOptions& options);

// The parameter box of `gait bake` and `gait demo` (degrees on the command
// line); the defaults are ParamBox's.
struct BakeCliOptions {
  std::vector<float> turn{-180.0f, 180.0f};
  std::vector<float> stride{ParamBox{}.stride.min, ParamBox{}.stride.max};
  std::vector<float> facing{-180.0f, 180.0f};
  std::vector<float> cadence{ParamBox{}.cadence.min, ParamBox{}.cadence.max};
  std::vector<int> grid{ParamBox{}.turn.count, ParamBox{}.stride.count, ParamBox{}.facing.count,
                        ParamBox{}.cadence.count};
  int refine = 1;
  int threads = 0;
  CLI::App* app = nullptr;
  void add_to(CLI::App* app);
  // MIN above MAX, or a grid over the bake's sample limit: the message for
  // usage_error(), or empty.
  std::string check() const;
  ParamBox box() const;
};

struct BakeOutput {
  BakeResult result;
  Coverage coverage;
};
// Bakes (one progress bar) and refuses a bake without a single valid sample,
// saying which ranges to widen.
Result<BakeOutput> run_bake(const CycleAnalysis& analysis, const BakeCliOptions& options,
                            bool progress);
// The JSON of `gait bake --json`; `with_samples` adds samples_detail, one
// entry per sample (params, outcome, reason, quality, terms, measures).
std::string bake_json(const BakeOutput& bake, const std::vector<std::string>& maps,
                      int indent = 2, bool with_samples = false);
// Declares the PNG maps <dir>/<name>.png of a bake as outputs (after the
// folder itself), then stages them.
Status declare_maps(Outputs& outputs, const std::string& dir, const char* option,
                    std::vector<std::string>* paths);
Status stage_maps(Outputs& outputs, const MotionAsset& asset, const std::vector<std::string>& paths);

// A .gait file is loaded; a clip (or the built-in walker) is analysed and
// baked with `bake_options`. `character` receives the imported character.
Result<std::shared_ptr<const MotionAsset>> load_or_bake(const SourceOptions& source,
                                                        const BakeCliOptions& bake_options,
                                                        std::optional<Character>* character);
// A recorded follow as .glb bytes (with the source's mesh when known).
Result<std::vector<uint8_t>> encode_follow_motion(const MotionAsset& asset,
                                                  const std::optional<Character>& source,
                                                  const FollowRecord& record);

}  // namespace gait::cli
