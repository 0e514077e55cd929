#include "cli_common.h"

#include <iostream>

namespace gait::cli {

void SourceOptions::add_to(CLI::App* app) {
  app->add_option("file", file, "glTF 2.0 (.gltf/.glb) or BVH (.bvh) walk clip");
  app->add_flag("--builtin", builtin, "use the built-in procedural walker (the default without a file)");
  app->add_option("--clip", clip, "glTF animation name (default: Walking/Walk or the first)");
  app->add_option("--clip-index", clip_index, "glTF animation index");
  app->add_option("--legs", legs,
                  "leg joints: hips=H,left=UPPER:LOWER:FOOT[:TOE],right=UPPER:LOWER:FOOT[:TOE]");
  app->add_option("--scale", scale, "BVH metres per file unit (default: detect from the leg length)");
  app->add_option("--up", up, "BVH up axis: auto, y or z")->check(CLI::IsMember({"auto", "y", "z"}));
  app->add_option("--frames", frames,
                  "clip frames A:B (inclusive, numbered as the analysis' source_frames; "
                  "A: or :B leave an end open) to take the cycle from");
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
  src.import.gltf.clip_name = o.clip;
  src.import.gltf.clip_index = o.clip_index;
  src.import.bvh.scale = o.scale;
  src.import.bvh.up = o.up == "y" ? UpAxis::kY : o.up == "z" ? UpAxis::kZ : UpAxis::kAuto;
  src.legs = o.legs;
  src.legs_field = "--legs";
  src.analysis.first_frame = range->first;
  src.analysis.last_frame = range->second;
  Result<LoadedCycle> loaded = import_and_analyze(src);
  if (!loaded.ok()) return loaded.status();
  return LoadedSource{std::move(loaded->character), std::move(loaded->analysis)};
}

int fail(const Status& status) {
  std::cerr << "gait: " << status.to_string() << "\n";
  return 1;
}

}  // namespace gait::cli
