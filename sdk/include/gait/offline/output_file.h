// Writing a file without destroying anything: the target is checked first
// (a regular file, or a symbolic link to one, written through; never a
// device, FIFO, socket or directory; never one of the inputs), the bytes go
// to a unique temporary file beside it (mkstemp) and replace the target by
// a rename only once they are all written. An existing target keeps its
// permissions; a new one gets 0666 less the umask.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gait/core/status.h"

namespace gait {

// Checks `path` as the target of a new file and returns where to write it
// (the final target of a symbolic link; `path` itself otherwise).
// `extension` (e.g. ".gait"; empty = any) is compared case-insensitively;
// `inputs` are the files the caller reads: the output may not be one of them
// (compared by identity, so another name of the same file counts).
// Errors: kInvalidArgument (empty path; wrong extension; an input), kIoError
// (a device, FIFO, socket or directory; a missing or non-directory parent).
Result<std::string> check_output_file(const std::string& path, std::string_view extension = {},
                                      std::span<const std::string> inputs = {});

// A temporary file beside a target, removed when destroyed unless it was
// committed (renamed onto the target).
class TempFile {
 public:
  // Creates "<dir>/.<name>.tmp-XXXXXX" beside `target` (mkstemp: a fresh
  // name, never an existing file). kIoError when the folder refuses.
  static Result<TempFile> create_beside(const std::string& target);

  TempFile(TempFile&& other) noexcept;
  TempFile& operator=(TempFile&& other) noexcept;
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile();

  const std::string& path() const { return path_; }
  const std::string& target() const { return target_; }
  // Writes `bytes` (replacing anything written before), flushes them to
  // disk and closes the file. kIoError (disk full, ...).
  Status write(std::span<const uint8_t> bytes);
  // Renames the written file onto the target. kIoError.
  Status commit();
  // Removes the file now (what the destructor does).
  void discard();

 private:
  TempFile() = default;
  int fd_ = -1;
  std::string path_, target_;
  bool committed_ = false;
};

// check_output_file(path), then a TempFile written and committed.
Status write_file_replacing(const std::string& path, std::span<const uint8_t> bytes);

// Lower-case extension of a path, with its dot (".gait"), or "".
std::string lower_extension(const std::string& path);

}  // namespace gait
