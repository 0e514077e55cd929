// libFuzzer harness: import_gltf() of arbitrary bytes written as a .gltf
// file into a fixture folder, with external buffers and images to find
// (gait/offline/gltf_importer.h, "External files").
//
// The fixture (made once per process under $TMPDIR):
//   <root>/secret.bin            outside the folder: 4,321 bytes of 'S'
//   <root>/cwd/clip.bin          the current directory during the run
//   <root>/model/                the folder: m.gltf (the input), clip.bin
//                                (a valid 32-byte clip), sub/clip.bin,
//                                in.bin -> sub/clip.bin (stays inside),
//                                out.bin -> ../secret.bin, up -> ..,
//                                fifo (a FIFO: reading it would block)
//
// Oracle, besides never a crash, hang or sanitizer report: every file the
// importer opens (seen through GltfImportOptions::on_open, i.e. through
// the tinygltf FsCallbacks it reads with) is a regular file whose real path
// lies inside <root>/model; an error has a documented code, names the
// source and never shows the outside file's size or bytes; a success is a
// consistent, finite Character.
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "gait/offline/gltf_importer.h"

namespace {

namespace fs = std::filesystem;

struct Fixture {
  fs::path root, folder, input, cwd;
  std::string inside;  // real path of the folder + "/"
};

void write(const fs::path& p, const void* data, size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) gait::fuzz::fail("fixture: cannot write", p.string());
}

const Fixture& fixture() {
  static const Fixture fx = [] {
    Fixture f;
    const char* tmp = std::getenv("TMPDIR");
    f.root = fs::path(tmp && *tmp ? tmp : "/tmp") /
             ("gait_fuzz_gltf_files." + std::to_string(getpid()));
    fs::remove_all(f.root);
    f.folder = f.root / "model";
    fs::create_directories(f.folder / "sub");
    fs::create_directories(f.root / "cwd");
    const std::string secret(4321, 'S');
    write(f.root / "secret.bin", secret.data(), secret.size());
    const float clip[8] = {0.0f, 1.0f, 1.0f, 1.0f, 1.0f, 2.0f, 2.0f, 2.0f};
    write(f.folder / "clip.bin", clip, sizeof clip);
    write(f.folder / "sub" / "clip.bin", clip, sizeof clip);
    write(f.root / "cwd" / "clip.bin", clip, sizeof clip);
    fs::create_symlink("sub/clip.bin", f.folder / "in.bin");
    fs::create_symlink("../secret.bin", f.folder / "out.bin");
    fs::create_symlink("..", f.folder / "up");
    if (mkfifo((f.folder / "fifo").c_str(), 0600) != 0)
      gait::fuzz::fail("fixture: mkfifo failed");
    f.inside = fs::canonical(f.folder).string() + "/";
    f.input = f.folder / "m.gltf";
    f.cwd = f.root / "cwd";
    return f;
  }();
  return fx;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const Fixture& fx = fixture();
  write(fx.input, data, size);
  gait::GltfImportOptions options;
  options.on_open = [&](const std::string& real) {
    gait::fuzz::require(real.compare(0, fx.inside.size(), fx.inside) == 0,
                        "opened a file outside the glTF's folder", real);
    std::error_code ec;
    gait::fuzz::require(fs::is_regular_file(real, ec), "opened a file that is not regular",
                        real);
  };
  const std::string src = fx.input.string();
  // The import runs in <root>/cwd, which holds a clip.bin too: a fallback
  // to the current directory would open it (and fail the oracle). Back to
  // libFuzzer's own directory afterwards (its corpus paths may be relative).
  const fs::path before = fs::current_path();
  fs::current_path(fx.cwd);
  const gait::Result<gait::Character> r = gait::import_gltf(src, options);
  fs::current_path(before);
  if (!r.ok()) {
    gait::fuzz::check_error(r.status(), src,
                            {gait::StatusCode::kParseError, gait::StatusCode::kUnsupported,
                             gait::StatusCode::kOutOfRange, gait::StatusCode::kNotFound,
                             gait::StatusCode::kIoError});
    // The outside file's size or bytes in the message, unless the input
    // itself wrote them.
    const std::string& m = r.status().message();
    const std::string_view in(reinterpret_cast<const char*>(data), size);
    for (const char* marker : {"4321", "SSSS"})
      gait::fuzz::require(m.find(marker) == std::string::npos ||
                              in.find(marker) != std::string_view::npos,
                          "the message tells about the file outside the folder", m);
    return 0;
  }
  gait::fuzz::check_character(*r);
  return 0;
}
