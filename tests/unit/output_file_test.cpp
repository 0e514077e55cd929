// Writing files without destroying anything (gait/offline/output_file.h),
// through the SDK's own writers: a device, FIFO or folder is refused and left
// as it was, a symbolic link is written through, a user's "<name>.tmp" is
// never touched, the target's permissions are kept, an input is never an
// output.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "gait/offline/asset_writer.h"
#include "gait/offline/bake.h"
#include "gait/offline/builtin_walker.h"
#include "gait/offline/import.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/gltf_exporter.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/offline/output_file.h"
#include "test_support.h"

namespace gait {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const MotionAsset& small_asset() {
  static const std::shared_ptr<const MotionAsset> asset = [] {
    const Character ch = builtin_character();
    Result<CycleAnalysis> a = analyze_cycle(ch, *detect_leg_map(ch.skeleton));
    BakeOptions o;
    o.box.turn.count = 3;
    o.box.stride.count = 3;
    o.box.facing.count = 3;
    o.box.cadence.count = 2;
    o.box.refine_levels = 0;
    return bake(a->cycle, o)->asset;
  }();
  return *asset;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = test::temp_dir(name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Nothing but `keep` in the folder: no temporary file left behind.
void expect_only(const fs::path& dir, std::set<std::string> keep) {
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_TRUE(keep.count(e.path().filename().string())) << "left behind: " << e.path();
}

TEST(OutputFile, AFifoALinkToADeviceAndAFolderAreRefusedAndLeftAsTheyWere) {
  const fs::path d = fresh_dir("output_file_special");
  ASSERT_EQ(mkfifo((d / "pipe.gait").c_str(), 0600), 0);
  fs::create_symlink("/dev/null", d / "null.gait");
  fs::create_directories(d / "folder.gait");
  for (const char* name : {"pipe.gait", "null.gait", "folder.gait"}) {
    const Status s = write_motion_asset(small_asset(), (d / name).string());
    EXPECT_EQ(s.code(), StatusCode::kIoError) << name << ": " << s.to_string();
  }
  struct stat st;
  ASSERT_EQ(lstat((d / "pipe.gait").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  ASSERT_EQ(lstat((d / "null.gait").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(fs::read_symlink(d / "null.gait"), "/dev/null");
  EXPECT_TRUE(fs::is_directory(d / "folder.gait"));
  const Status glb = export_glb(builtin_character(), (d / "folder.gait").string());
  EXPECT_EQ(glb.code(), StatusCode::kIoError) << glb.to_string();
  expect_only(d, {"pipe.gait", "null.gait", "folder.gait"});
}

TEST(OutputFile, ALinkToAFileIsWrittenThrough) {
  const fs::path d = fresh_dir("output_file_link");
  std::ofstream(d / "real.gait") << "old";
  fs::create_symlink("real.gait", d / "link.gait");
  ASSERT_TRUE(write_motion_asset(small_asset(), (d / "link.gait").string()).ok());
  EXPECT_TRUE(fs::is_symlink(d / "link.gait"));
  EXPECT_EQ(read_text(d / "real.gait").substr(0, 4), "GAIT");
  // A link to a file not made yet: the file is made.
  fs::create_symlink("later.glb", d / "soon.glb");
  ASSERT_TRUE(export_glb(builtin_character(), (d / "soon.glb").string()).ok());
  EXPECT_TRUE(fs::is_symlink(d / "soon.glb"));
  EXPECT_EQ(read_text(d / "later.glb").substr(0, 4), "glTF");
  expect_only(d, {"real.gait", "link.gait", "soon.glb", "later.glb"});
}

TEST(OutputFile, AUsersTmpFileBesideTheTargetIsNeverTouched) {
  const fs::path d = fresh_dir("output_file_tmp");
  std::ofstream(d / "walk.gait.tmp") << "mine";
  ASSERT_TRUE(write_motion_asset(small_asset(), (d / "walk.gait").string()).ok());
  EXPECT_EQ(read_text(d / "walk.gait.tmp"), "mine");
  expect_only(d, {"walk.gait", "walk.gait.tmp"});
}

TEST(OutputFile, TheTargetKeepsItsPermissions) {
  const fs::path d = fresh_dir("output_file_mode");
  std::ofstream(d / "walk.gait") << "old";
  ASSERT_EQ(chmod((d / "walk.gait").c_str(), 0640), 0);
  ASSERT_TRUE(write_motion_asset(small_asset(), (d / "walk.gait").string()).ok());
  struct stat st;
  ASSERT_EQ(stat((d / "walk.gait").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  // A new file gets 0666 less the umask, as fopen would give it.
  const mode_t mask = umask(022);
  umask(mask);
  ASSERT_TRUE(write_motion_asset(small_asset(), (d / "new.gait").string()).ok());
  ASSERT_EQ(stat((d / "new.gait").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0666u & ~mask);
}

TEST(OutputFile, CheckOutputFile) {
  const fs::path d = fresh_dir("output_file_check");
  std::ofstream(d / "in.glb") << "x";
  fs::create_hard_link(d / "in.glb", d / "same.glb");
  const std::string in = (d / "in.glb").string();
  Result<std::string> r = check_output_file("");
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status().message(), "the output path is empty");
  r = check_output_file(in, ".glb", std::span(&in, 1));
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  // Another name of the same file is the same file.
  r = check_output_file((d / "same.glb").string(), ".glb", std::span(&in, 1));
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().to_string();
  r = check_output_file((d / "WALK.GLB").string(), ".glb");
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  r = check_output_file((d / "walk.bvh").string(), ".glb");
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  r = check_output_file((d / "no" / "such" / "walk.glb").string());
  EXPECT_EQ(r.status().code(), StatusCode::kIoError);
}

TEST(OutputFile, ATempFileIsRemovedUnlessCommitted) {
  const fs::path d = fresh_dir("output_file_temp");
  std::string path;
  {
    Result<TempFile> t = TempFile::create_beside((d / "walk.gait").string());
    ASSERT_TRUE(t.ok()) << t.status().to_string();
    path = t->path();
    EXPECT_EQ(fs::path(path).parent_path(), d);
    EXPECT_TRUE(fs::exists(path));
    const uint8_t b[3] = {1, 2, 3};
    ASSERT_TRUE(t->write(b).ok());
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(d / "walk.gait"));
  Result<TempFile> t = TempFile::create_beside((d / "walk.gait").string());
  const uint8_t b[3] = {1, 2, 3};
  ASSERT_TRUE(t->write(b).ok());
  ASSERT_TRUE(t->commit().ok());
  EXPECT_EQ(fs::file_size(d / "walk.gait"), 3u);
  expect_only(d, {"walk.gait"});
}

}  // namespace
}  // namespace gait
