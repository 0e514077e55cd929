// docs/errors.md says what `gait` prints when something fails: each case
// here runs the program on an input that fails, checks the first line it
// prints on stderr and its exit code, and checks that the page shows that
// very line. Every "gait: ..." line in the page's code blocks must come from
// a case here, so the page cannot drift from the program.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace gait {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << s;
}

struct GaitRun {
  int exit_code = -1;
  std::string first_line;  // of stderr
  std::string err;
};

// Runs `gait ARGS` in `dir` (a shell word each; none holds a quote).
GaitRun run_gait(const fs::path& dir, const std::vector<std::string>& args) {
  std::string cmd = "cd '" + dir.string() + "' && '" + GAIT_CLI_PATH + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " >stdout.txt 2>stderr.txt";
  const int status = std::system(cmd.c_str());
  GaitRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_text(dir / "stderr.txt");
  r.first_line = r.err.substr(0, r.err.find('\n'));
  return r;
}

// The CMU walk with line `line_prefix...` replaced, or one frame value.
std::string cmu_with(const std::string& text, const std::string& line_prefix,
                     const std::string& line) {
  const size_t at = text.find(line_prefix);
  if (at == std::string::npos) return {};
  const size_t end = text.find('\n', at);
  return text.substr(0, at) + line + text.substr(end);
}

const char kTwoJointBvh[] =
    "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Leg\n  {\n    OFFSET 0 -1 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n    {\n      OFFSET 0 -1 0\n    }\n  }\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.1\n0 1 0 0 0 0 0 0 0\n0 1 0 0 0 0 10 0 0\n";

struct Case {
  const char* name;
  std::vector<std::string> args;
  int exit_code;
  std::string line;  // the first line on stderr, exactly as in docs/errors.md
  bool needs_data = false;
};

// The inputs the cases fail on, in one folder per test (ctest runs the
// tests of a suite in parallel processes).
class ErrorsDoc : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::temp_dir(std::string("errors_doc_") +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A .glb of the walker, a small bake of it, a truncated copy.
    ASSERT_EQ(run_gait(dir_, {"export", "--builtin", "-o", "walker.glb"}).exit_code, 0);
    ASSERT_EQ(run_gait(dir_, {"bake", "--builtin", "-o", "walker.gait", "--grid", "9", "9", "5",
                              "3", "--refine", "0"})
                  .exit_code,
              0);
    const std::string glb = read_text(dir_ / "walker.glb");
    write_text(dir_ / "cut.glb", glb.substr(0, 1000));
    const std::string gait = read_text(dir_ / "walker.gait");
    write_text(dir_ / "cut.gait", gait.substr(0, 20));
    fs::copy_file(fs::path(GAIT_SOURCE_DIR) / "tests" / "data" / "asset_v1_small.gait",
                  dir_ / "old.gait", fs::copy_options::overwrite_existing);
    write_text(dir_ / "two_joints.bvh", kTwoJointBvh);
    std::string broken = kTwoJointBvh;
    broken.replace(broken.find("Zrotation Xrotation Yrotation\n    End"), 29,
                   "Zrotation Xrotation");
    write_text(dir_ / "broken.bvh", broken);
    fs::create_directories(dir_ / "clips.glb");
    write_text(dir_ / "walk.fbx", "not a clip\n");
    // glTFs whose buffer is outside their folder or missing.
    const std::string doc =
        R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"name": "root"}],
            "skins": [{"joints": [0]}], "buffers": [{"byteLength": 8, "uri": "URI"}]})";
    auto with_uri = [&](const std::string& uri) {
      std::string d = doc;
      d.replace(d.find("URI"), 3, uri);
      return d;
    };
    write_text(dir_ / "secret.bin", std::string(4321, 'S'));
    write_text(dir_ / "model" / "walk.gltf", with_uri("../secret.bin"));
    write_text(dir_ / "model" / "lonely.gltf", with_uri("walk.bin"));
    // Path files.
    write_text(dir_ / "path.json", R"({"waypoints": [[0, 3], [2, 5]], "speed": 1.2})");
    write_text(dir_ / "sped.json", "{\"waypoints\": [[0, 3]],\n \"sped\": 1.0}\n");
    write_text(dir_ / "slow.json", R"({"waypoints": [[0, 3]], "speed": 1e-30})");
    write_text(dir_ / "comma.json", "{\"waypoints\": [[0, 3],\n  [2, 5],\n]}\n");
    write_text(dir_ / "fast.json", R"({"waypoints": [[0, 3]], "speed": 9})");
    write_text(dir_ / "long.json", R"({"waypoints": [[0, 1000]]})");
    // Outputs that may not be replaced.
    mkfifo((dir_ / "pipe.gait").c_str(), 0600);
    fs::create_directories(dir_ / "taken.gait");
    fs::create_symlink("report.md", dir_ / "report.json");
    fs::create_directories(dir_ / "demo_out");
    write_text(dir_ / "demo_out" / "analysis.json", "{\"mine\": true}\n");
    // Derived from the shared data (linked or rewritten here, never copied
    // into the repository).
    const fs::path data = test::data_dir();
    if (!data.empty()) {
      fs::create_symlink(data / "gltf" / "CesiumMan.glb", dir_ / "CesiumMan.glb");
      fs::create_symlink(data / "gltf" / "RobotExpressive.glb", dir_ / "RobotExpressive.glb");
      const std::string cmu = read_text(data / "bvh" / "cmu_02_01_walk.bvh");
      write_text(dir_ / "slow_walk.bvh", cmu_with(cmu, "Frame Time:", "Frame Time: 2"));
      // Frame 20's root x position (the first value of its line) 1e38.
      const size_t motion = cmu.find("Frame Time:");
      size_t at = cmu.find('\n', motion) + 1;
      for (int k = 0; k < 20; ++k) at = cmu.find('\n', at) + 1;
      const size_t value_end = cmu.find(' ', at);
      write_text(dir_ / "far_walk.bvh", cmu.substr(0, at) + "1e38" + cmu.substr(value_end));
    }
  }

  fs::path dir_;
};

std::vector<Case> cases() {
  return {
      // Files and clips.
      {"no such file", {"analyze", "walk.bvh"}, 1, "gait: NotFound: walk.bvh: no such file"},
      {"a folder", {"analyze", "clips.glb"}, 1,
       "gait: IoError: clips.glb: is a folder; expected a glTF or BVH file"},
      {"unknown type", {"analyze", "walk.fbx"}, 2,
       "gait: 'walk.fbx': expected a .gltf, .glb or .bvh file (any case)"},
      {"no such clip", {"analyze", "CesiumMan.glb", "--clip", "Walk"}, 1,
       "gait: NotFound: CesiumMan.glb: no animation named 'Walk'; the file has: animation_0", true},
      {"legs not found", {"analyze", "two_joints.bvh"}, 1,
       "gait: NotFound: two_joints.bvh: leg map: found no two legs (a leg is a chain of at least 3 "
       "joints that leaves the pelvis and reaches the lowest points of the pose); found lowest "
       "joints: 'Leg_End' (0 up), 'Leg' (1 up), 'Hips' (2 up); no joint has two chains reaching "
       "them. give them with --legs hips=H,left=UPPER:LOWER:FOOT[:TOE],right=... (naming schemes "
       "recognized: CMU/Mixamo, 3ds Max / cgspeed, Daz, ASF/AMC, VRM, Blender/Rigify, Unreal, "
       "CesiumMan). Joints: Hips, Leg, Leg_End"},
      {"an IK rig", {"analyze", "RobotExpressive.glb"}, 1,
       "gait: Unsupported: RobotExpressive.glb: leg map: the left foot 'Foot.L' is not a child of "
       "the lower leg 'LowerLeg.L': this looks like an IK rig whose feet are driven by targets, "
       "not by the leg chain. Gait needs a forward-kinematic leg (upper leg -> lower leg -> "
       "foot); bake the IK to FK in your DCC tool first",
       true},
      {"not a walk", {"analyze", "slow_walk.bvh"}, 1,
       "gait: Unsupported: slow_walk.bvh: slow_walk: not a walk: one cycle (7980 frames) lasts "
       "266 s and moves at 0.0052 m/s; a walk cycle lasts 0.25..5 s and moves at 0.05..10 m/s; "
       "check the clip's frame rate: it plays at 0.5 frames per second (a BVH's Frame Time is "
       "seconds per frame, e.g. 0.0083333 for 120 fps)",
       true},
      {"an absurd BVH value", {"analyze", "far_walk.bvh"}, 1,
       "gait: OutOfRange: far_walk.bvh:208: joint 'Hips' Xposition is 1e+38: 5.6444e+36 m at "
       "0.056444 m per file unit; Gait takes positions within 10 km",
       true},
      {"a malformed BVH", {"analyze", "broken.bvh"}, 1,
       "gait: ParseError: broken.bvh:9: expected 3 channel names (2 so far), got end of line"},
      {"a truncated GLB", {"analyze", "cut.glb"}, 1,
       "gait: ParseError: cut.glb: not a valid GLB: the header says the file has 445736 bytes, it "
       "has 1000 (truncated?)"},
      {"a file outside the folder", {"analyze", "model/walk.gltf"}, 1,
       "gait: Unsupported: model/walk.gltf: buffers[0].uri '../secret.bin' is refused: it has a "
       "'..' segment; a glTF's external buffers and images must be files in its own folder or "
       "below"},
      {"a missing buffer file", {"analyze", "model/lonely.gltf"}, 1,
       "gait: NotFound: model/lonely.gltf: buffers[0].uri 'walk.bin': no such file in the glTF's "
       "folder"},
      {"a truncated asset", {"follow", "cut.gait", "--path", "path.json"}, 1,
       "gait: Corrupt: cut.gait: byte 20: truncated: file has 20 bytes, a Gait header needs 28"},
      {"an asset of an older Gait", {"follow", "old.gait", "--path", "path.json"}, 1,
       "gait: Unsupported: old.gait: byte 4: asset version 1 holds the ungraded quality of an "
       "older Gait (no quality terms; a minimum quality would select other samples than it "
       "says); rebake it with this Gait (version 3)"},
      // Bake.
      {"no valid sample",
       {"bake", "--builtin", "-o", "new.gait", "--grid", "5", "5", "3", "3", "--stride-range", "2",
        "2.5"},
       1,
       "gait: Unsupported: bake: none of the 225 samples is valid (IK 225, continuity 0, "
       "collision 0 discarded); widen --stride-range 2 2.5 (leaves out 1) to take in the clip's "
       "own motion (turn 0, stride 1, facing 0, cadence 1)"},
      {"a grid too big", {"bake", "--builtin", "-o", "new.gait", "--grid", "1000", "1000", "100", "1"},
       2,
       "gait: --grid 1000 1000 100 1: 100000000 samples, more than a bake takes (20,000,000)"},
      // Follow.
      {"an unknown key", {"follow", "walker.gait", "--path", "sped.json"}, 1,
       "gait: ParseError: sped.json:2:2: unknown key \"sped\" (did you mean \"speed\"?); a path "
       "file has \"waypoints\", \"speed\" and \"facing\""},
      {"a speed that cannot move", {"follow", "walker.gait", "--path", "slow.json"}, 1,
       "gait: ParseError: slow.json:1:25: \"speed\": expected a speed in metres per second from "
       "0.05 to 10, got 1e-30 (slower than that a character stands still and never arrives)"},
      {"a JSON syntax error", {"follow", "walker.gait", "--path", "comma.json"}, 1,
       "gait: ParseError: comma.json:3:1: not valid JSON: syntax error while parsing value - "
       "unexpected ']'; expected '[', '{', or a literal"},
      {"a path faster than the asset", {"follow", "walker.gait", "--path", "fast.json"}, 0,
       "gait: note: fast.json: \"speed\" 9 m/s is more than this asset walks straight (1.60 m/s "
       "at --min-quality 0): the character walks at most that fast"},
      {"an export too long", {"follow", "walker.gait", "--path", "long.json", "--export", "long.glb"},
       1,
       "gait: OutOfRange: --export long.glb: the walk takes about 833 s (1000 m at 1.2 m/s); "
       "--export records at most 600 s of motion: shorten the path or leave --export out"},
      // Outputs.
      {"a wrong extension", {"export", "--builtin", "-o", "walker.bvh"}, 1,
       "gait: InvalidArgument: -o walker.bvh: expected a file name ending in .glb (the format "
       "written there)"},
      {"a FIFO", {"bake", "--builtin", "-o", "pipe.gait"}, 1,
       "gait: IoError: -o pipe.gait: is a FIFO; an output must be a regular file (or a new one)"},
      {"a folder as output", {"bake", "--builtin", "-o", "taken.gait"}, 1,
       "gait: IoError: -o taken.gait: is a directory; an output must be a regular file (or a new "
       "one)"},
      {"the input itself", {"export", "walker.glb", "-o", "walker.glb"}, 1,
       "gait: InvalidArgument: -o walker.glb: is the input 'walker.glb' itself; write the output "
       "elsewhere"},
      {"a missing folder", {"bake", "--builtin", "-o", "nowhere/walk.gait"}, 1,
       "gait: IoError: -o nowhere/walk.gait: its folder 'nowhere' does not exist"},
      {"one file for two outputs",
       {"suite", "walker.gait", "--markdown", "report.md", "--json", "report.json"}, 1,
       "gait: InvalidArgument: --json report.json: is also the output --markdown report.md; give "
       "each its own file"},
      {"a folder with a user's files", {"demo", "--out", "demo_out"}, 1,
       "gait: InvalidArgument: --out demo_out: holds files the demo did not write and would "
       "replace: analysis.json; give --force to replace them, or another --out"},
      // The command line.
      {"an unknown command", {"analyse", "walker.glb"}, 2,
       "gait: unknown command 'analyse'; the commands are analyze, export, bake, follow, suite, "
       "demo, figures"},
      {"a value that is not a number", {"follow", "walker.gait", "--path", "path.json",
                                        "--min-quality", "nan"},
       2, "gait: --min-quality: 'nan' is not a number from 0 to 1"},
      {"a value out of range", {"bake", "--builtin", "-o", "new.gait", "--stride-range", "-5", "1e30"},
       2, "gait: --stride-range: '-5' is not a number from 0 to 10"},
      {"MIN above MAX", {"bake", "--builtin", "-o", "new.gait", "--turn-range", "90", "-90"}, 2,
       "gait: --turn-range 90 -90: MIN is above MAX"},
      {"an option that does not apply", {"analyze", "two_joints.bvh", "--clip", "Walk"}, 2,
       "gait: --clip chooses a glTF animation, but 'two_joints.bvh' is a BVH file, which holds one "
       "clip"},
      {"a file and --builtin", {"analyze", "walker.glb", "--builtin"}, 2,
       "gait: give a file or --builtin, not both"},
      {"a missing option", {"bake", "--builtin"}, 2, "gait: --output is required"},
  };
}

// The "gait: ..." lines of the page's code blocks.
std::vector<std::string> documented_lines() {
  std::istringstream in(read_text(fs::path(GAIT_SOURCE_DIR) / "docs" / "errors.md"));
  std::vector<std::string> out;
  bool code = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("```", 0) == 0) {
      code = !code;
      continue;
    }
    if (code && line.rfind("gait: ", 0) == 0) out.push_back(line);
  }
  return out;
}

TEST_F(ErrorsDoc, EachCasePrintsWhatThePageSays) {
  const std::vector<std::string> doc = documented_lines();
  const bool have_data = !test::data_dir().empty();
  if (!have_data && test::under_ci()) FAIL() << "test data not found; required under CI=true";
  for (const Case& c : cases()) {
    if (c.needs_data && !have_data) continue;
    const GaitRun r = run_gait(dir_, c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.name << ": " << r.err;
    EXPECT_EQ(r.first_line, c.line) << c.name;
    EXPECT_NE(std::find(doc.begin(), doc.end(), c.line), doc.end())
        << c.name << ": docs/errors.md does not show\n" << c.line;
  }
  if (!have_data) GTEST_SKIP() << "the cases on the shared data were skipped (no test data)";
}

TEST(ErrorsDocPage, EveryLineOnThePageComesFromACase) {
  std::set<std::string> produced;
  for (const Case& c : cases()) produced.insert(c.line);
  for (const std::string& line : documented_lines())
    EXPECT_TRUE(produced.count(line)) << "docs/errors.md shows a line no case produces:\n" << line;
}

}  // namespace
}  // namespace gait
