// libFuzzer harness: parse_gltf() on arbitrary bytes, GLB or glTF JSON
// (gait/offline/gltf_importer.h).
//
// Oracle: never a crash, hang, sanitizer report or exception; an error is a
// documented code with a message naming the source; a success is a Character
// whose skeleton, clip and mesh are consistent and finite.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.h"
#include "gait/offline/gltf_importer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const gait::Result<gait::Character> r =
      gait::parse_gltf(std::span<const uint8_t>(data, size), "fuzz.glb");
  if (!r.ok()) {
    // Default options: no clip name (so no kNotFound), fps 30 (so no
    // kInvalidArgument).
    gait::fuzz::check_error(r.status(), "fuzz.glb",
                            {gait::StatusCode::kParseError, gait::StatusCode::kUnsupported,
                             gait::StatusCode::kOutOfRange});
    return 0;
  }
  gait::fuzz::check_character(*r);
  return 0;
}
