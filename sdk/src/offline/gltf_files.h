// Internal (not installed): what the glTF importer checks before tinygltf
// reads anything, and the file-system callbacks tinygltf reads through.
//
// - External buffers and images are read from the glTF's own folder (and
//   below) only: a uri that is an absolute path, has a drive letter or a URI
//   scheme, has a '..' segment (after percent-decoding, as tinygltf decodes
//   it), or whose real path (through symbolic links) lies outside the folder
//   is refused with a message that names the uri and the field, and says
//   nothing about the file it points at. tinygltf's fallback to the current
//   directory is never taken.
// - A GLB's header and chunk lengths are checked first, so that each wrong
//   length gets its own message (tinygltf says "Invalid glTF binary.").
// - Integer fields tinygltf reads as unsigned (accessor and bufferView
//   byteOffset, byteLength, byteStride, count) are refused when negative
//   (tinygltf would take a negative byteOffset as a missing one, i.e. 0).
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gait/core/status.h"

namespace gait::gltf_files {

// A buffer or image uri of the document, as written and as tinygltf
// decodes it, with the field that holds it ("buffers[0].uri").
struct UriField {
  std::string field;
  std::string uri;
  std::string decoded;
};

// At most this many nodes (as many as a skin may have joints): bounds
// tinygltf's work (some 5 us and 0.7 KB a node) before it runs.
inline constexpr size_t kMaxNodes = size_t{1} << 16;

// Checks the JSON text: negative unsigned fields are refused (kParseError,
// "<src>: accessors[2].byteOffset: -4 is negative ..."), so is a document of
// more than kMaxNodes nodes (kUnsupported), and every external buffer or
// image uri is collected in *uris (data: URIs are left out).
// Malformed JSON is left for tinygltf to report.
Status scan_json(std::string_view json, const std::string& src, std::vector<UriField>* uris);

// The GLB container: header, JSON chunk and optional BIN chunk lengths.
// kParseError with the length that is wrong. On success *json is the JSON
// chunk.
Status check_glb_layout(std::span<const uint8_t> bytes, const std::string& src,
                        std::string_view* json);

// Why a (decoded) relative uri may not be read, without touching the file
// system; empty when it may: "an absolute path", "a '..' segment", ...
std::string lexical_refusal(std::string_view decoded_uri);

// The file-system side of one import: tinygltf's FsCallbacks point here.
class ExternalFiles {
 public:
  // `base_dir` is the folder handed to tinygltf (the glTF's parent, "." for
  // none); `allow` false refuses every external file (in-memory documents).
  ExternalFiles(std::string base_dir, bool allow, std::vector<UriField> uris,
                std::function<void(const std::string&)> on_open);

  tinygltf::FsCallbacks callbacks();

  // The refusals that need no file system (lexical_refusal of each uri),
  // before tinygltf runs; the callbacks make the same checks again.
  Status check_uris(const std::string& src);

  // The first refusal, as a Status (kUnsupported for a path outside the
  // folder, kNotFound for a missing buffer file, kIoError for a file that
  // cannot be read); Ok when there is none. `load_failed` says whether
  // tinygltf failed the load (a missing image is only a warning there).
  Status first_error(const std::string& src, bool load_failed) const;
  bool refused_any() const { return !refusals_.empty(); }

 private:
  struct Refusal {
    StatusCode code;
    std::string decoded;  // the uri as tinygltf asked for it
    std::string why;
  };
  // The real path to open for `path` (one of tinygltf's candidates), or
  // empty with a refusal recorded (or nothing recorded for tinygltf's
  // current-directory candidate, which is never used).
  std::string resolve(const std::string& path, bool record);
  void refuse(StatusCode code, const std::string& decoded, const std::string& why);
  std::string field_of(const std::string& decoded) const;

  static bool exists(const std::string& path, void* self);
  static std::string expand(const std::string& path, void* self);
  static bool read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* self);
  static bool write(std::string* err, const std::string& path,
                    const std::vector<unsigned char>& bytes, void* self);

  std::string base_dir_;
  std::string prefix_;     // base_dir_ + "/" as tinygltf joins it
  std::string base_real_;  // canonical base_dir_ ("" if it cannot be resolved)
  bool allow_ = false;
  std::vector<UriField> uris_;
  std::function<void(const std::string&)> on_open_;
  std::vector<Refusal> refusals_;
};

}  // namespace gait::gltf_files
