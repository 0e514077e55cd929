// Character: what an importer returns — a skeleton, one clip and, when the
// source has one, a skinned mesh (used by the samples and the exporter).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/type_precision.hpp>

#include "gait/core/clip.h"
#include "gait/core/math.h"
#include "gait/core/skeleton.h"

namespace gait {

struct SkinnedMesh {
  std::vector<Vec3> positions;  // bind pose, model space (metres, Y up)
  std::vector<Vec3> normals;
  std::vector<Vec2> uvs;                 // optional (empty)
  std::vector<glm::u16vec4> joints;      // indices into Skeleton joints
  std::vector<Vec4> weights;             // sum to 1
  std::vector<uint32_t> indices;         // triangles
  std::vector<Mat4> inverse_bind;        // one per Skeleton joint
  Vec4 base_color{0.8f, 0.8f, 0.8f, 1.0f};
  std::vector<uint8_t> base_color_image;  // encoded PNG/JPEG, optional
  std::string base_color_mime;            // "image/png" or "image/jpeg"
};

struct Character {
  std::string name;       // e.g. the file stem or "builtin_walker"
  std::string source;     // the path it came from, or "<builtin>"
  std::string clip_name;  // the clip chosen from the source
  Skeleton skeleton;      // model space = world: Y up, metres
  Clip clip;              // locals of skeleton joints; roots carry world motion
  std::optional<SkinnedMesh> mesh;
};

}  // namespace gait
