// What the `gait` commands do to the files around them: outputs checked
// before any work, nothing existing touched until the whole command has
// succeeded, no temporary file left behind (also after SIGINT or SIGTERM),
// inputs never overwritten; and the command line's own answers (--version,
// exit codes, .GAIT, --max-time, --threads).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "test_support.h"

namespace gait {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

struct GaitRun {
  int exit_code = -1;
  std::string out, err;
};

GaitRun gait(const fs::path& dir, const std::vector<std::string>& args) {
  std::string cmd = "cd '" + dir.string() + "' && '" + GAIT_CLI_PATH + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " >stdout.txt 2>stderr.txt";
  const int status = std::system(cmd.c_str());
  GaitRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(dir / "stdout.txt");
  r.err = read_text(dir / "stderr.txt");
  fs::remove(dir / "stdout.txt");
  fs::remove(dir / "stderr.txt");
  return r;
}

fs::path fresh(const std::string& name) {
  const fs::path d = test::temp_dir(name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The names in `dir` (not recursive), to see what a command left.
std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> n;
  for (const auto& e : fs::directory_iterator(dir)) n.insert(e.path().filename().string());
  return n;
}

const std::vector<std::string> kSmallBake = {"--grid", "5", "5", "3", "3", "--refine", "0"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(CliOutputs, AFifoOrALinkToADeviceIsNotReplaced) {
  const fs::path d = fresh("cli_special");
  ASSERT_EQ(mkfifo((d / "pipe.gait").c_str(), 0600), 0);
  fs::create_symlink("/dev/null", d / "null.gait");
  for (const char* out : {"pipe.gait", "null.gait"}) {
    const GaitRun r = gait(d, with({"bake", "--builtin", "-o", out}, kSmallBake));
    EXPECT_EQ(r.exit_code, 1) << out << ": " << r.err;
    EXPECT_NE(r.err.find("an output must be a regular file"), std::string::npos) << r.err;
  }
  struct stat st;
  ASSERT_EQ(lstat((d / "pipe.gait").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(fs::read_symlink(d / "null.gait"), "/dev/null");
  EXPECT_EQ(names_in(d), (std::set<std::string>{"pipe.gait", "null.gait"}));
}

TEST(CliOutputs, AFailingCommandLeavesTheOldOutputAsItWas) {
  const fs::path d = fresh("cli_failing");
  write_text(d / "good.gait", "keep me");
  // The maps folder cannot be made: refused before the bake, good.gait kept.
  GaitRun r = gait(d, with({"bake", "--builtin", "-o", "good.gait", "--maps", "/proc/nope"},
                           kSmallBake));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(read_text(d / "good.gait"), "keep me");
  // A bake without a valid sample writes nothing.
  r = gait(d, with({"bake", "--builtin", "-o", "good.gait", "--stride-range", "2", "2.5"},
                   kSmallBake));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("none of the 225 samples is valid"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(d / "good.gait"), "keep me");
  r = gait(d, with({"bake", "--builtin", "-o", "fresh.gait", "--stride-range", "2", "2.5"},
                   kSmallBake));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(names_in(d), (std::set<std::string>{"good.gait"}));
}

TEST(CliOutputs, ExportNeverOverwritesItsInput) {
  const fs::path d = fresh("cli_input");
  ASSERT_EQ(gait(d, {"export", "--builtin", "-o", "walk.glb"}).exit_code, 0);
  const std::string glb = read_text(d / "walk.glb");
  fs::create_hard_link(d / "walk.glb", d / "same.glb");
  for (const char* out : {"walk.glb", "same.glb"}) {
    const GaitRun r = gait(d, {"export", "walk.glb", "-o", out});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("is the input 'walk.glb' itself"), std::string::npos) << r.err;
  }
  EXPECT_EQ(read_text(d / "walk.glb"), glb);
  // A BVH "exported" onto itself: refused by its extension, left as it was.
  const std::string bvh =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n"
      "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n";
  write_text(d / "w.bvh", bvh);
  const GaitRun r = gait(d, {"export", "w.bvh", "-o", "w.bvh"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(read_text(d / "w.bvh"), bvh);
}

TEST(CliOutputs, AUsersTmpFileIsLeftAloneAndNoTemporaryFileStays) {
  const fs::path d = fresh("cli_tmp");
  write_text(d / "walk.gait.tmp", "mine");
  const GaitRun r = gait(d, with({"bake", "--builtin", "-o", "walk.gait"}, kSmallBake));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(d / "walk.gait.tmp"), "mine");
  EXPECT_EQ(read_text(d / "walk.gait").substr(0, 4), "GAIT");
  EXPECT_EQ(names_in(d), (std::set<std::string>{"walk.gait", "walk.gait.tmp"}));
}

// Starts `gait bake` on the default box (tens of seconds), waits for its
// temporary file, sends `sig`, and checks that nothing is left.
void interrupt_a_bake(int sig) {
  const fs::path d = fresh(std::string("cli_signal_") + std::to_string(sig));
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (chdir(d.c_str()) != 0) _exit(99);
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(GAIT_CLI_PATH, GAIT_CLI_PATH, "bake", "--builtin", "-o", "sig.gait", "--maps", "maps",
          static_cast<char*>(nullptr));
    _exit(98);
  }
  // The temporary file beside the output shows the command is under way.
  bool seen = false;
  for (int i = 0; i < 600 && !seen; ++i) {
    for (const std::string& n : names_in(d)) seen = seen || n.find("sig.gait.tmp") != std::string::npos;
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(seen) << "no temporary file beside sig.gait within 60 s";
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
  EXPECT_TRUE(names_in(d).empty()) << "left behind: " << *names_in(d).begin();
}

TEST(CliOutputs, SigintRemovesTheTemporaryFiles) { interrupt_a_bake(SIGINT); }
TEST(CliOutputs, SigtermRemovesTheTemporaryFiles) { interrupt_a_bake(SIGTERM); }

TEST(CliOutputs, DemoReplacesItsOwnFilesButAUsersOnlyWithForce) {
  const fs::path d = fresh("cli_demo");
  fs::create_directories(d / "out");
  write_text(d / "out" / "analysis.json", "{\"mine\": true}");
  const std::vector<std::string> demo = with({"demo", "--out", "out"}, kSmallBake);
  GaitRun r = gait(d, demo);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("holds files the demo did not write and would replace: analysis.json"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(read_text(d / "out" / "analysis.json"), "{\"mine\": true}");
  EXPECT_EQ(names_in(d / "out"), (std::set<std::string>{"analysis.json"}));
  // With --force the demo writes; run again, it replaces its own files.
  r = gait(d, with(demo, {"--force"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(d / "out" / "analysis.json"), "{\"mine\": true}");
  r = gait(d, demo);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // A file it wrote, changed since by the user, is the user's.
  write_text(d / "out" / "motion.glb", "edited");
  r = gait(d, demo);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("would replace: motion.glb"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(d / "out" / "motion.glb"), "edited");
}

// ---------------------------------------------------------------------------
// The command line.

TEST(CliUsage, VersionPrintsTheVersionAndExitsZero) {
  const fs::path d = fresh("cli_version");
  const GaitRun r = gait(d, {"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "gait " GAIT_EXPECT_VERSION "\n");  // the project version (CMake)
  EXPECT_EQ(gait(d, {"--help"}).exit_code, 0);
  EXPECT_EQ(gait(d, {"bake", "--help"}).exit_code, 0);
}

TEST(CliUsage, MistakesInTheCommandLineExitWithTwoBeforeAnyWork) {
  const fs::path d = fresh("cli_usage");
  const std::vector<std::vector<std::string>> wrong = {
      {},
      {"analyse"},
      {"bake", "--builtin"},
      {"bake", "--builtin", "-o", "x.gait", "--threads", "100000"},
      {"bake", "--builtin", "-o", "x.gait", "--stride-range", "-5", "1e30"},
      {"bake", "--builtin", "-o", "x.gait", "--cadence-range", "0", "1"},
      {"bake", "--builtin", "-o", "x.gait", "--grid", "0", "5", "5", "5"},
      {"follow", "--builtin", "--path", "p.json", "--min-quality", "nan"},
      {"follow", "--builtin", "--path", "p.json", "--max-time", "-1"},
      {"analyze", "--builtin", "--scale", "0.01"},
      {"analyze", "--builtin", "--nope"},
  };
  for (const auto& args : wrong) {
    const GaitRun r = gait(d, args);
    std::string shown;
    for (const std::string& a : args) shown += " " + a;
    EXPECT_EQ(r.exit_code, 2) << "gait" << shown << ": " << r.err;
    EXPECT_EQ(r.err.rfind("gait: ", 0), 0u) << r.err;
  }
  EXPECT_TRUE(names_in(d).empty());
}

TEST(CliUsage, AGaitAssetInAnyCaseAndMaxTime) {
  const fs::path d = fresh("cli_asset_case");
  ASSERT_EQ(gait(d, with({"bake", "--builtin", "-o", "WALK.GAIT"}, kSmallBake)).exit_code, 0);
  write_text(d / "p.json", R"({"waypoints": [[0, 20]], "speed": 1.0})");
  // A .GAIT is an asset (not a clip of an unknown type), and --max-time
  // stops the walk: 20 m do not fit in 5 s.
  const GaitRun r = gait(d, {"follow", "WALK.GAIT", "--path", "p.json", "--max-time", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_FALSE(report["arrived"].get<bool>());
  EXPECT_NEAR(report["time_s"].get<double>(), 5.0, 1.0 / 60.0);
  EXPECT_EQ(report["ticks"].get<int>(), 300);
}

}  // namespace
}  // namespace gait
