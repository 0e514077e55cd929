// One entry point for every source: .gltf/.glb, .bvh, or the built-in walker.
#pragma once

#include <string>

#include "gait/core/status.h"
#include "gait/offline/bvh_importer.h"
#include "gait/offline/character.h"
#include "gait/offline/cycle_analysis.h"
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

// Where a walk cycle comes from, and how to find its legs and its cycle.
struct CycleSource {
  std::string path;      // .gltf/.glb/.bvh; empty = the built-in walker
  ImportOptions import;  // for a file
  // The legs by name, "hips=H,left=UPPER:LOWER:FOOT[:TOE],right=..."
  // (parse_leg_map_names); empty = found from the skeleton.
  std::string legs;
  // What the caller calls the legs string in its messages ("--legs",
  // "gait_asset_bake_desc.legs").
  std::string legs_field = "legs";
  CycleAnalysisOptions analysis;  // frame range and contact thresholds
};

struct LoadedCycle {
  Character character;
  CycleAnalysis analysis;
};

// Imports the character (or makes the built-in walker), finds its legs and
// analyses its cycle: the one way every front end (the command line, the C
// API, the sample) goes from a source to a cycle. Errors: the importer's
// own (they name the file); a malformed legs string as
// "<legs_field>: <why>"; legs not found or a cycle that is not a walk as
// "<source>: <why>".
Result<LoadedCycle> import_and_analyze(const CycleSource& source);

}  // namespace gait
