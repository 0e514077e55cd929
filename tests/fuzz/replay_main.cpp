// A main() for compilers without libFuzzer (e.g. GCC): runs the harness's
// LLVMFuzzerTestOneInput once on each file given, or on each file in each
// directory given, so that the seed corpora and saved crash inputs replay as
// ordinary tests. Arguments starting with '-' (libFuzzer flags) are ignored.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <algorithm>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

int run_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "replay: cannot read %s\n", p.string().c_str());
    return 1;
  }
  const std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                   std::istreambuf_iterator<char>()};
  LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  int inputs = 0, errors = 0;
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') continue;
    const fs::path p = argv[i];
    if (fs::is_directory(p)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files) {
        errors += run_file(f);
        ++inputs;
      }
    } else {
      errors += run_file(p);
      ++inputs;
    }
  }
  std::printf("replay: %d inputs, %d unreadable\n", inputs, errors);
  return errors == 0 && inputs > 0 ? 0 : 1;
}
