// Shared helpers for tests: where the real test clips live.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace gait::test {

inline bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// ../shared/data beside the project root, or $GAIT_TEST_DATA. Empty if absent.
inline std::filesystem::path data_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("GAIT_TEST_DATA"); env && *env) {
    if (fs::is_directory(env)) return env;
    return {};
  }
  const fs::path p = fs::path(GAIT_SOURCE_DIR) / ".." / "shared" / "data";
  if (fs::is_directory(p)) return fs::canonical(p);
  return {};
}

inline std::filesystem::path temp_dir(const std::string& name) {
  auto p = std::filesystem::path(GAIT_BINARY_DIR) / "test_tmp" / name;
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace gait::test

// Skips the test when the shared data is absent; fails instead under CI=true.
#define GAIT_REQUIRE_DATA(path_var)                                          \
  const std::filesystem::path path_var = ::gait::test::data_dir();           \
  if (path_var.empty()) {                                                    \
    if (::gait::test::under_ci()) {                                          \
      FAIL() << "test data not found (../shared/data or GAIT_TEST_DATA); "   \
                "it is required under CI=true";                              \
    } else {                                                                 \
      GTEST_SKIP() << "test data not found: put it at ../shared/data beside " \
                      "the project root or set GAIT_TEST_DATA";              \
    }                                                                        \
  }
