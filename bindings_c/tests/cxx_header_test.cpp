// gait.h compiles as C++ (this file is built as C++11 with -pedantic
// -Werror) and links from C++: the declarations are extern "C".
#include "gait.h"

#include <cstdio>
#include <cstring>
#include <type_traits>

static_assert(std::is_standard_layout<gait_controller_desc>::value, "C layout");
static_assert(std::is_trivially_copyable<gait_tick_input>::value, "plain data");
static_assert(sizeof(gait_result) == 4, "gait_result is 32-bit (GAIT_RESULT_FORCE_32)");
static_assert(sizeof(gait_transform) == 10 * sizeof(float), "no padding in gait_transform");
static_assert(sizeof(gait_mat4) == 16 * sizeof(float), "no padding in gait_mat4");

int main() {
  int failures = 0;
  if (gait_get_version() != GAIT_VERSION) ++failures;
  if (std::strncmp(gait_result_string(GAIT_RESULT_CORRUPT), "GAIT_RESULT_CORRUPT", 19) != 0)
    ++failures;
  // A zero-initialized desc is the C idiom; value-initialization is C++'s.
  gait_asset_load_desc desc = {};
  gait_asset* asset = nullptr;
  char text[256];
  gait_error err = {text, sizeof text, 0, GAIT_RESULT_OK};
  desc.path = "/nonexistent/file.gait";
  if (gait_asset_load(&desc, &asset, &err) != GAIT_RESULT_NOT_FOUND) ++failures;
  if (asset != nullptr || err.result != GAIT_RESULT_NOT_FOUND || text[0] == '\0') ++failures;
  if (failures) std::fprintf(stderr, "cxx_header_test: %d failures\n", failures);
  else std::printf("cxx_header_test: ok (%s)\n", text);
  return failures ? 1 : 0;
}
