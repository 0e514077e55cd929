#include "outputs.h"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "gait/runtime/asset_file.h"

namespace gait::cli {
namespace {

namespace fs = std::filesystem;

// The pending temporary files and created folders of every live Outputs, in
// fixed storage the signal handler can read without allocating (it may only
// call async-signal-safe functions: unlink, rmdir, signal, raise).
struct Slot {
  volatile sig_atomic_t used;
  char path[PATH_MAX];
};
constexpr int kSlots = 128;
Slot g_files[kSlots];
Slot g_folders[kSlots];

int claim(Slot* slots, const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i)
    if (!slots[i].used) {
      std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
      slots[i].used = 1;
      return i;
    }
  return -1;
}

void release(Slot* slots, const std::string& path) {
  for (int i = 0; i < kSlots; ++i)
    if (slots[i].used && path == slots[i].path) {
      slots[i].used = 0;
      return;
    }
}

extern "C" void remove_pending_and_die(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_files[i].used) unlink(g_files[i].path);
  // rmdir removes only empty folders: a few passes take nested ones from
  // the inside out whatever their slots.
  for (int pass = 0; pass < 8; ++pass)
    for (int i = kSlots - 1; i >= 0; --i)
      if (g_folders[i].used) rmdir(g_folders[i].path);
  signal(sig, SIG_DFL);
  raise(sig);
}

// SIGINT and SIGTERM held back while a temporary file is created and
// registered, so that none is left unregistered.
class BlockSignals {
 public:
  BlockSignals() {
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, SIGINT);
    sigaddset(&s, SIGTERM);
    sigprocmask(SIG_BLOCK, &s, &old_);
  }
  ~BlockSignals() { sigprocmask(SIG_SETMASK, &old_, nullptr); }

 private:
  sigset_t old_;
};

// Two names of one target: the same existing file, or the same new path.
bool same_target(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

}  // namespace

void install_signal_cleanup() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = &remove_pending_and_die;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

Outputs::~Outputs() {
  BlockSignals hold;
  for (File& f : files_) {
    const std::string temp = f.temp.path();
    f.temp.discard();
    if (!temp.empty()) release(g_files, temp);
  }
  for (auto it = created_folders_.rbegin(); it != created_folders_.rend(); ++it) {
    if (!committed_) {
      std::error_code ec;
      if (fs::is_empty(*it, ec)) fs::remove(*it, ec);
    }
    release(g_folders, *it);
  }
}

void Outputs::add_input(const std::string& path) {
  if (!path.empty()) inputs_.push_back(path);
}

Status Outputs::add_file(const std::string& path, std::string_view extension,
                         const char* option) {
  const std::string name = std::string(option) + " " + path;
  if (path.empty()) return {StatusCode::kInvalidArgument, std::string(option) + ": the path is empty"};
  if (!extension.empty() && lower_extension(path) != extension)
    return {StatusCode::kInvalidArgument,
            name + ": expected a file name ending in " + std::string(extension) +
                " (the format written there)"};
  Result<std::string> target = check_output_file(path, {}, inputs_);
  if (!target.ok()) return {target.status().code(), option + std::string(" ") + target.status().message()};
  for (const File& f : files_)
    if (same_target(f.temp.target(), *target))
      return {StatusCode::kInvalidArgument,
              name + ": is also the output " + f.option + " " + f.path + "; give each its own file"};
  BlockSignals hold;
  Result<TempFile> temp = TempFile::create_beside(*target);
  if (!temp.ok()) return {temp.status().code(), option + std::string(" ") + temp.status().message()};
  if (claim(g_files, temp->path()) < 0)
    return {StatusCode::kInternal, "too many output files for one command"};
  files_.push_back({path, option, std::move(*temp)});
  return Status::Ok();
}

Status Outputs::add_folder(const std::string& path, const char* option) {
  const std::string name = std::string(option) + " " + path;
  if (path.empty()) return {StatusCode::kInvalidArgument, std::string(option) + ": the path is empty"};
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      return {StatusCode::kIoError, name + ": is not a folder"};
    return Status::Ok();
  }
  // The levels that do not exist yet, outermost first.
  std::vector<fs::path> missing;
  for (fs::path p = fs::absolute(path, ec); !p.empty() && !fs::exists(p, ec);
       p = p.parent_path()) {
    missing.insert(missing.begin(), p);
    if (p == p.parent_path()) break;
  }
  BlockSignals hold;
  for (const fs::path& p : missing) {
    if (!fs::create_directory(p, ec) && ec)
      return {StatusCode::kIoError, name + ": cannot create the folder '" + p.string() + "': " +
                                        ec.message()};
    created_folders_.push_back(p.string());
    claim(g_folders, p.string());
  }
  return Status::Ok();
}

Status Outputs::stage(const std::string& path, std::span<const uint8_t> bytes) {
  for (File& f : files_)
    if (f.path == path) {
      if (f.staged) return {StatusCode::kInternal, path + ": staged twice"};
      f.staged = true;
      f.hash = asset_content_hash(bytes);
      if (Status st = f.temp.write(bytes); !st.ok())
        return {st.code(), f.option + " " + st.message()};
      return Status::Ok();
    }
  return {StatusCode::kInternal, path + ": an output that was not declared"};
}

uint64_t Outputs::staged_hash(const std::string& path) const {
  for (const File& f : files_)
    if (f.path == path) return f.hash;
  return 0;
}

Status Outputs::stage(const std::string& path, std::string_view text) {
  return stage(path, std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

Status Outputs::commit() {
  for (const File& f : files_)
    if (!f.staged) return {StatusCode::kInternal, f.path + ": declared but never written"};
  BlockSignals hold;
  for (File& f : files_) {
    const std::string temp = f.temp.path();
    if (Status st = f.temp.commit(); !st.ok()) return {st.code(), f.option + " " + st.message()};
    release(g_files, temp);
  }
  committed_ = true;
  return Status::Ok();
}

}  // namespace gait::cli
