#include "cli_common.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace gait::cli {

int usage_error(const std::string& message, const std::string& command) {
  std::cerr << "gait: " << message << "\n"
            << "run 'gait " << (command.empty() ? "" : command + " ") << "--help' for the options\n";
  return kExitUsage;
}

int fail(const Status& status) {
  std::cerr << "gait: " << status.to_string() << "\n";
  return kExitFailure;
}

namespace {

// The value as typed, shortened for a message.
std::string typed(const std::string& s) {
  return "'" + (s.size() > 40 ? s.substr(0, 40) + "..." : s) + "'";
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

CLI::Validator number_in(double lo, double hi, bool open_low) {
  const std::string range = (open_low ? "above " + number_text(lo) + " and up to "
                                      : "from " + number_text(lo) + " to ") +
                            number_text(hi);
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) ||
            (open_low ? !(v > lo) : !(v >= lo)) || !(v <= hi))
          return typed(s) + " is not a number " + range;
        return {};
      },
      "number " + range);
}

CLI::Validator integer_in(long long lo, long long hi) {
  const std::string range = "from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        long long v = 0;
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || ec != std::errc() || p != s.data() + s.size() || v < lo || v > hi)
          return typed(s) + " is not a whole number " + range;
        return {};
      },
      "integer " + range);
}

void SourceOptions::add_to(CLI::App* a) {
  app = a;
  a->add_option("file", file, "glTF 2.0 (.gltf/.glb) or BVH (.bvh) walk clip");
  a->add_flag("--builtin", builtin, "use the built-in procedural walker (the default without a file)");
  a->add_option("--clip", clip, "glTF animation name (default: Walking/Walk or the first)");
  a->add_option("--clip-index", clip_index, "glTF animation index")->check(integer_in(0, 1 << 20));
  a->add_option("--legs", legs,
                "leg joints: hips=H,left=UPPER:LOWER:FOOT[:TOE],right=UPPER:LOWER:FOOT[:TOE]");
  a->add_option("--scale", scale, "BVH metres per file unit (default: detect from the leg length)")
      ->check(number_in(0.0, 1000.0, /*open_low=*/true));
  a->add_option("--up", up, "BVH up axis: auto, y or z")->check(CLI::IsMember({"auto", "y", "z"}));
  a->add_option("--frames", frames,
                "clip frames A:B (inclusive, numbered as the analysis' source_frames; "
                "A: or :B leave an end open) to take the cycle from");
}

bool SourceOptions::is_gait_asset() const { return !file.empty() && lower_extension(file) == ".gait"; }

std::string SourceOptions::check(bool assets) const {
  auto given_opt = [&](const char* name) { return app && app->count(name) > 0; };
  if (builtin && !file.empty()) return "give a file or --builtin, not both";
  const std::string ext = lower_extension(file);
  const bool gltf = ext == ".gltf" || ext == ".glb";
  const bool bvh = ext == ".bvh";
  if (!file.empty() && !gltf && !bvh && !(assets && ext == ".gait"))
    return "'" + file + "': expected a .gltf, .glb or .bvh file" +
           std::string(assets ? " or a baked .gait asset" : "") + " (any case)";
  const std::string what = use_builtin() ? "the built-in walker" : "'" + file + "'";
  if (given_opt("--clip") && given_opt("--clip-index"))
    return "--clip and --clip-index choose the same thing; give one";
  if (!gltf && (given_opt("--clip") || given_opt("--clip-index")))
    return std::string(given_opt("--clip") ? "--clip" : "--clip-index") +
           " chooses a glTF animation, but " + what +
           (bvh ? " is a BVH file, which holds one clip"
                : is_gait_asset() ? " is a baked asset" : " has one clip");
  if (!bvh && (given_opt("--scale") || given_opt("--up")))
    return std::string(given_opt("--scale") ? "--scale" : "--up") + " is for BVH files, not " +
           what;
  if (is_gait_asset() && (given_opt("--legs") || given_opt("--frames")))
    return std::string(given_opt("--legs") ? "--legs" : "--frames") +
           " is for clips, not the baked asset '" + file + "'";
  if (Result<std::pair<int, int>> range = frame_range(); !range.ok())
    return range.status().message();
  if (!legs.empty()) {
    Result<LegMapNames> parsed = parse_leg_map_names(legs);
    if (!parsed.ok()) return "--legs: " + parsed.status().message();
  }
  return {};
}

ImportOptions SourceOptions::import_options() const {
  ImportOptions io;
  io.gltf.clip_name = clip;
  io.gltf.clip_index = clip_index;
  io.bvh.scale = scale;
  io.bvh.up = up == "y" ? UpAxis::kY : up == "z" ? UpAxis::kZ : UpAxis::kAuto;
  return io;
}

Result<std::pair<int, int>> SourceOptions::frame_range() const {
  if (frames.empty()) return std::pair<int, int>{-1, -1};
  const size_t colon = frames.find(':');
  auto bad = [&] {
    return Status{StatusCode::kInvalidArgument,
                  "--frames: expected A:B with frame numbers A <= B (A: or :B for an open end), "
                  "got '" + frames + "'"};
  };
  if (colon == std::string::npos) return bad();
  auto number = [](const std::string& t, int* out) {
    if (t.empty()) return true;  // open end
    if (t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) return false;
    *out = std::stoi(t);
    return true;
  };
  int a = -1, b = -1;
  if (!number(frames.substr(0, colon), &a) || !number(frames.substr(colon + 1), &b)) return bad();
  if (a >= 0 && b >= 0 && b < a) return bad();
  if (a < 0 && b >= 0) a = 0;
  return std::pair<int, int>{a, b};
}

Result<LoadedSource> load_source(const SourceOptions& o) {
  if (o.use_builtin() && !o.file.empty())
    return Status{StatusCode::kInvalidArgument, "give a file or --builtin, not both"};
  Result<std::pair<int, int>> range = o.frame_range();
  if (!range.ok()) return range.status();
  CycleSource src;
  if (!o.use_builtin()) src.path = o.file;
  src.import = o.import_options();
  src.legs = o.legs;
  src.legs_field = "--legs";
  src.analysis.first_frame = range->first;
  src.analysis.last_frame = range->second;
  Result<LoadedCycle> loaded = import_and_analyze(src);
  if (!loaded.ok()) return loaded.status();
  return LoadedSource{std::move(loaded->character), std::move(loaded->analysis)};
}

}  // namespace gait::cli
