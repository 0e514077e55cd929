#include "gait/offline/import.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "gait/offline/builtin_walker.h"

namespace gait {

Result<Character> import_character(const std::string& path, const ImportOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec))
    return Status{StatusCode::kNotFound, path + ": no such file"};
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
