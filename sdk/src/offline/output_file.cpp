#include "gait/offline/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

namespace gait {
namespace {

namespace fs = std::filesystem;

Status io_error(const std::string& path, const std::string& what, int err = 0) {
  return {StatusCode::kIoError, path + ": " + what + (err ? std::string(": ") + std::strerror(err) : "")};
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  q += s;
  q += '\'';
  return q;
}

const char* kind_of(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "a directory";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a regular file";
}

// 0666 less the process umask (read without changing it where Linux tells
// it, else by the umask() round trip).
mode_t new_file_mode() {
  mode_t mask = 022;
  bool known = false;
  if (FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f))
      if (std::strncmp(line, "Umask:", 6) == 0) {
        mask = static_cast<mode_t>(std::strtol(line + 6, nullptr, 8));
        known = true;
        break;
      }
    std::fclose(f);
  }
  if (!known) {
    mask = umask(022);
    umask(mask);
  }
  return 0666 & ~mask;
}

}  // namespace

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Result<std::string> check_output_file(const std::string& path, std::string_view extension,
                                      std::span<const std::string> inputs) {
  if (path.empty()) return Status{StatusCode::kInvalidArgument, "the output path is empty"};
  if (!extension.empty() && lower_extension(path) != extension)
    return Status{StatusCode::kInvalidArgument,
                  path + ": expected a " + std::string(extension) + " file name"};
  // A symbolic link is written through: the file it leads to is the target.
  // (weakly_canonical alone does not follow a link to a file not made yet.)
  std::string target = path;
  struct stat lst;
  for (int hops = 0; lstat(target.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode); ++hops) {
    std::error_code ec;
    const fs::path to = fs::read_symlink(target, ec);
    if (ec || hops >= 40)
      return io_error(path, "cannot follow the symbolic link" + (ec ? ": " + ec.message() : ""));
    target = (to.is_absolute() ? to : fs::path(target).parent_path() / to).string();
  }
  if (target != path) {
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(target, ec);
    if (!ec) target = real.string();
  }
  struct stat st;
  if (stat(target.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      return io_error(path, std::string("is ") + kind_of(st) +
                                "; an output must be a regular file (or a new one)");
    for (const std::string& in : inputs) {
      std::error_code ec;
      if (!in.empty() && fs::equivalent(target, in, ec))
        return Status{StatusCode::kInvalidArgument,
                      path + ": is the input '" + in + "' itself; write the output elsewhere"};
    }
  } else if (errno != ENOENT) {
    return io_error(path, "cannot be checked", errno);
  } else {
    fs::path parent = fs::path(target).parent_path();
    if (parent.empty()) parent = ".";
    struct stat pst;
    const std::string folder = parent.string();
    if (stat(parent.c_str(), &pst) != 0)
      return io_error(path, "its folder " + quoted(folder) + " does not exist");
    if (!S_ISDIR(pst.st_mode)) return io_error(path, quoted(folder) + " is not a folder");
  }
  return target;
}

Result<TempFile> TempFile::create_beside(const std::string& target) {
  const fs::path t(target);
  fs::path dir = t.parent_path();
  std::string tmpl = (dir.empty() ? fs::path(".") : dir).string() + "/." +
                     t.filename().string() + ".tmp-XXXXXX";
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) return io_error(target, "cannot create a temporary file beside it", errno);
  TempFile f;
  f.fd_ = fd;
  f.path_ = tmpl;
  f.target_ = target;
  return f;
}

TempFile::TempFile(TempFile&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)),
      path_(std::move(o.path_)),
      target_(std::move(o.target_)),
      committed_(std::exchange(o.committed_, true)) {
  o.path_.clear();
}

TempFile& TempFile::operator=(TempFile&& o) noexcept {
  if (this != &o) {
    discard();
    fd_ = std::exchange(o.fd_, -1);
    path_ = std::move(o.path_);
    target_ = std::move(o.target_);
    committed_ = std::exchange(o.committed_, true);
    o.path_.clear();
  }
  return *this;
}

TempFile::~TempFile() { discard(); }

void TempFile::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!committed_ && !path_.empty()) ::unlink(path_.c_str());
  path_.clear();
  committed_ = true;
}

Status TempFile::write(std::span<const uint8_t> bytes) {
  if (fd_ < 0) return io_error(path_, "is closed");
  if (ftruncate(fd_, 0) != 0 || lseek(fd_, 0, SEEK_SET) != 0)
    return io_error(path_, "cannot be rewritten", errno);
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return io_error(target_, "wrote " + std::to_string(done) + " of " +
                                   std::to_string(bytes.size()) + " bytes",
                      errno);
    }
    done += static_cast<size_t>(n);
  }
  // The target's permissions if it exists, else those of a new file.
  struct stat st;
  const mode_t mode = stat(target_.c_str(), &st) == 0 ? (st.st_mode & 07777) : new_file_mode();
  if (fchmod(fd_, mode) != 0) return io_error(path_, "cannot set its permissions", errno);
  if (fsync(fd_) != 0) return io_error(target_, "cannot flush it to disk", errno);
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) return io_error(target_, "close failed", errno);
  return Status::Ok();
}

Status TempFile::commit() {
  if (committed_ || path_.empty()) return io_error(target_, "nothing to commit");
  if (fd_ >= 0) return io_error(target_, "commit before write");
  if (::rename(path_.c_str(), target_.c_str()) != 0)
    return io_error(target_, "cannot replace it", errno);
  committed_ = true;
  path_.clear();
  return Status::Ok();
}

Status write_file_replacing(const std::string& path, std::span<const uint8_t> bytes) {
  Result<std::string> target = check_output_file(path);
  if (!target.ok()) return target.status();
  Result<TempFile> tmp = TempFile::create_beside(*target);
  if (!tmp.ok()) return tmp.status();
  GAIT_RETURN_IF_ERROR(tmp->write(bytes));
  return tmp->commit();
}

}  // namespace gait
