#include "gait/offline/import.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "gait/offline/builtin_walker.h"
#include "gait/offline/leg_map_detect.h"

namespace gait {

Result<Character> import_character(const std::string& path, const ImportOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) return Status{StatusCode::kNotFound, path + ": no such file"};
  if (fs::is_directory(st))
    return Status{StatusCode::kIoError, path + ": is a folder; expected a glTF or BVH file"};
  if (!fs::is_regular_file(st))
    return Status{StatusCode::kIoError, path + ": is not a regular file; expected a glTF or BVH file"};
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".gltf" || ext == ".glb") return import_gltf(path, options.gltf);
  if (ext == ".bvh") return import_bvh(path, options.bvh);
  return Status{StatusCode::kUnsupported,
                path + ": unknown file type '" + ext +
                    "'; Gait reads glTF 2.0 (.gltf, .glb) and BVH (.bvh)"};
}

Character builtin_character() { return make_builtin_walker(); }

Result<LoadedCycle> import_and_analyze(const CycleSource& source) {
  LoadedCycle out;
  if (source.path.empty()) {
    out.character = builtin_character();
  } else {
    Result<Character> ch = import_character(source.path, source.import);
    if (!ch.ok()) return ch.status();
    out.character = std::move(ch).value();
  }
  LegMapNames names;
  if (!source.legs.empty()) {
    Result<LegMapNames> parsed = parse_leg_map_names(source.legs);
    if (!parsed.ok())
      return Status{parsed.status().code(), source.legs_field + ": " + parsed.status().message()};
    names = *parsed;
  }
  Result<LegMap> legs = detect_leg_map(out.character, names);
  if (!legs.ok())
    return Status{legs.status().code(), out.character.source + ": " + legs.status().message()};
  Result<CycleAnalysis> analysis = analyze_cycle(out.character, *legs, source.analysis);
  if (!analysis.ok())
    return Status{analysis.status().code(),
                  out.character.source + ": " + analysis.status().message()};
  out.analysis = std::move(analysis).value();
  return out;
}

}  // namespace gait
