// .glb exporter: a Character as a skinned, animated glTF 2.0 binary that the
// Khronos glTF validator accepts without errors.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gait/core/status.h"
#include "gait/offline/character.h"

namespace gait {

struct GltfExportOptions {
  // Writes the skinned mesh, skin and material when the character has a mesh.
  bool include_mesh = true;
};

// Writes `character` to `path` as .glb:
// - one scene; a node per joint with its rest TRS, parented as the skeleton
//   (several roots get a common identity node "Skeleton" above them, because
//   a skin's joints need a common root);
// - the clip as one animation named clip_name: one key per frame at
//   t = frame / fps seconds, LINEAR translations and rotations, scale STEP
//   when constant over the clip, LINEAR otherwise;
// - when there is a mesh (and include_mesh): positions (with min/max),
//   normals, TEXCOORD_0, JOINTS_0 (unsigned short), WEIGHTS_0 (float,
//   renormalised), UNSIGNED_INT indices and a material with the base colour
//   factor and image. The mesh node is a scene root without a transform;
// - a skin over all joints in every case (with the mesh's inverse bind
//   matrices, or the inverse rest pose without a mesh), so a skeleton-only
//   file imports again.
// Errors: kInvalidArgument (inconsistent character: skeleton, clip or mesh
// sizes disagree, non-finite values, indices out of range, an empty path),
// kIoError (the target is a device, FIFO or folder, or cannot be written).
// The file is written by write_file_replacing() (output_file.h): an existing
// file is replaced only by a complete one.
Status export_glb(const Character& character, const std::string& path,
                  const GltfExportOptions& options = {});

// The same .glb as bytes in memory; the errors of export_glb() but kIoError.
Result<std::vector<uint8_t>> encode_glb(const Character& character,
                                        const GltfExportOptions& options = {});

}  // namespace gait
