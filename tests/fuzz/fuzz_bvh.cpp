// libFuzzer harness: parse_bvh() on arbitrary text (gait/offline/bvh_importer.h).
//
// Oracle: parse_bvh never crashes, hangs or trips a sanitizer, and every
// answer is one of the documented ones. An error is a Status with a message
// that starts with the source name; a success is a Character whose skeleton
// and clip validate and whose numbers are all finite.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.h"
#include "gait/offline/bvh_importer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // The first byte, when the text starts with "#" (never valid BVH), picks
  // non-default options so that the unit, axis and frame-range paths are
  // fuzzed too; otherwise the defaults (auto everything) are used.
  gait::BvhImportOptions options;
  if (size >= 2 && data[0] == '#') {
    const uint8_t o = data[1];
    options.up = static_cast<gait::UpAxis>(o % 3);
    options.scale = (o & 4) ? 0.01f : 0.0f;
    options.first_frame = (o & 8) ? 1 : -1;
    options.last_frame = (o & 16) ? 2 : -1;
  }
  const gait::Result<gait::Character> r = gait::parse_bvh(text, "fuzz.bvh", options);
  if (!r.ok()) {
    gait::fuzz::check_error(r.status(), "fuzz.bvh",
                            {gait::StatusCode::kParseError, gait::StatusCode::kOutOfRange,
                             gait::StatusCode::kUnsupported});
    return 0;
  }
  gait::fuzz::check_character(*r);
  return 0;
}
