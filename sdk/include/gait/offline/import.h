// One entry point for every source: .gltf/.glb, .bvh, or the built-in walker.
#pragma once

#include <string>

#include "gait/core/status.h"
#include "gait/offline/bvh_importer.h"
#include "gait/offline/character.h"
#include "gait/offline/gltf_importer.h"

namespace gait {

struct ImportOptions {
  GltfImportOptions gltf;  // clip by name or index, resampling rate
  BvhImportOptions bvh;    // unit scale, up axis, frame range
};

// Chooses the importer by the file's extension (case-insensitive);
// an unknown extension is kUnsupported, a missing file kNotFound, a folder
// (or a device, FIFO, socket) kIoError.
Result<Character> import_character(const std::string& path,
                                   const ImportOptions& options = {});

// The built-in procedural walker (37 frames at 30 fps, with a body mesh).
Character builtin_character();

}  // namespace gait
