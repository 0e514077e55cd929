#include "gait/offline/import.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "gait/offline/builtin_walker.h"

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

}  // namespace gait
