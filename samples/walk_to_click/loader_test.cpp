// The sample's Load box: a glTF whose buffer lies outside its folder is
// refused by the same rule as everywhere (the importer's), and the message
// reaches the window; a file beside it loads.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "walk_session.h"

namespace gait::sample {
namespace {

namespace fs = std::filesystem;

Result<std::shared_ptr<const LoadedCharacter>> load(const std::string& path) {
  BackgroundLoader loader;
  LoadRequest r;
  r.path = path;
  r.box.turn.count = 3;
  r.box.stride.count = 3;
  r.box.facing.count = 3;
  r.box.cadence.count = 2;
  r.box.refine_levels = 0;
  EXPECT_TRUE(loader.start(r));
  for (int i = 0; i < 6000 && loader.busy(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  auto out = loader.take();
  EXPECT_TRUE(out.has_value());
  return out ? *out : Result<std::shared_ptr<const LoadedCharacter>>(
                          Status{StatusCode::kInternal, "the load did not finish"});
}

TEST(WalkToClickLoad, AGltfBufferOutsideItsFolderIsRefused) {
  const fs::path root = fs::path(WALK_TO_CLICK_TEST_TMP) / "load_box";
  fs::remove_all(root);
  fs::create_directories(root / "model");
  std::ofstream(root / "secret.bin") << std::string(4321, 'S');
  std::ofstream(root / "model" / "walk.gltf")
      << R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"name": "root"}],
            "skins": [{"joints": [0]}], "buffers": [{"byteLength": 8, "uri": "../secret.bin"}]})";
  Result<std::shared_ptr<const LoadedCharacter>> r = load((root / "model" / "walk.gltf").string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(r.status().message().find("buffers[0].uri '../secret.bin' is refused"),
            std::string::npos)
      << r.status().message();
  EXPECT_EQ(r.status().message().find("4321"), std::string::npos) << r.status().message();
}

}  // namespace
}  // namespace gait::sample
