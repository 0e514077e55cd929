// glTF 2.0 importer (.gltf JSON or .glb binary): a skinned skeleton, one
// animation resampled at a fixed rate and, when present, the skinned mesh.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "gait/core/status.h"
#include "gait/offline/character.h"

namespace gait {

struct GltfImportOptions {
  // Chooses the animation by name; empty = use clip_index.
  std::string clip_name;
  // Index into animations[]. -1 = the animation named "Walking" or "Walk"
  // (case-insensitive) if there is one, else the first.
  int clip_index = -1;
  // The clip is resampled at this fixed rate (frames per second, > 0)
  // whatever the key timing of the source.
  float sample_fps = 30.0f;
  // Index into skins[]: its joints become the skeleton.
  int skin_index = 0;
  // Called with the real path of each external buffer or image file just
  // before it is opened (after the folder check below passed); optional.
  // For audits and tests: the fuzz harness checks with it that nothing
  // outside the glTF's folder is ever opened.
  std::function<void(const std::string& real_path)> on_open;
};

// Imports a glTF 2.0 file.
// Skeleton: the skin's joints, parents before children; a joint's parent is
// its nearest ancestor node that is also a joint. Duplicate or empty names are
// made unique ("Foot.L", "Foot.L#2"; "node_<i>" for an empty name).
// Model space is the scene's world space (Y up, metres): the nodes above the
// root joints (e.g. a Z-up conversion node) and any non-joint nodes between
// joints are folded into the joints' local transforms, per frame.
// Clip: every translation/rotation/scale channel on those nodes, sampled at
// sample_fps from the animation's first to its last key time
// (frame_count = floor(duration * fps + 1e-4) + 1); STEP, LINEAR (slerp) and
// CUBICSPLINE. Mesh: the first mesh on a node that uses the skin, all its
// triangle primitives merged, positions/normals in bind-pose model space.
// External files: a buffer or image uri (other than a data: URI) is read
// from the glTF's own folder or below, and from nowhere else (not from the
// current directory either). A uri that is an absolute path, starts with a
// drive letter, has a URI scheme ("file:"), has a '..' segment (after
// percent-decoding), or whose real path (through symbolic links) lies
// outside the folder is kUnsupported; the message names the field and the
// uri, and says nothing about the file it points at. A missing buffer file
// is kNotFound (a missing image is left out, as tinygltf does).
// Errors: kNotFound (no file; clip name not found, message lists the names),
// kParseError (not glTF, out-of-range index, bad accessor, non-finite value,
// a negative byteOffset, byteLength, byteStride or count, a GLB whose
// header or chunk lengths disagree with its size; the message names the
// field or the length), kUnsupported (no skin, no animation),
// kOutOfRange (clip_index/skin_index beyond the file; a clip of more than
// 100000 frames or 8M joint transforms), kInvalidArgument (sample_fps not
// positive), kUnsupported also for accessors of more than 2^24 numbers.
Result<Character> import_gltf(const std::string& path, const GltfImportOptions& options = {});

// Same, from a .glb or .gltf JSON document in memory (for the fuzzer and for
// tests). `source_name` is used in messages and as the character name.
// Buffers and images must be embedded (GLB chunk or data: URIs); an external
// URI is a kUnsupported error here.
Result<Character> parse_gltf(std::span<const uint8_t> bytes, const std::string& source_name,
                             const GltfImportOptions& options = {});

// Names of the animations of a file, in file order ("animation_<i>" for an
// unnamed one), for --clip help and error messages.
Result<std::vector<std::string>> list_gltf_clips(const std::string& path);

}  // namespace gait
