// The outputs of one `gait` command, checked before any work and written
// all at once at the end (gait/offline/output_file.h does one file):
//
// - declare each output first (file or folder): the file must be a regular
//   file, a symbolic link to one (written through) or new, with the
//   extension of its format; devices, FIFOs, sockets and folders are
//   refused, so is an output that is one of the command's inputs or another
//   of its outputs. A unique temporary file is created beside each target
//   right away (mkstemp), which also proves the folder is writable.
// - stage each output's bytes into its temporary file as the work goes;
// - commit() renames them all into place once the command has succeeded.
//
// Until then nothing existing is touched: on failure (or when the Outputs
// is destroyed without commit()) the temporary files are removed, and so
// are folders this command created and left empty; on SIGINT or SIGTERM
// install_signal_cleanup()'s handler removes them before the process dies.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gait/core/status.h"
#include "gait/offline/output_file.h"

namespace gait::cli {

// Installs the SIGINT/SIGTERM handler that removes the pending temporary
// files (and the folders created for them) of every live Outputs.
void install_signal_cleanup();

class Outputs {
 public:
  Outputs() = default;
  Outputs(const Outputs&) = delete;
  Outputs& operator=(const Outputs&) = delete;
  ~Outputs();

  // A file the command reads: no output may be it.
  void add_input(const std::string& path);
  // An output file `path` given by `option` (for messages, e.g. "-o"),
  // whose name must end with `extension` (e.g. ".gait"; any case).
  Status add_file(const std::string& path, std::string_view extension, const char* option);
  // An output folder (created now if missing, removed again on failure if
  // this command created it and it is still empty).
  Status add_folder(const std::string& path, const char* option);

  // The bytes of a declared output, once.
  Status stage(const std::string& path, std::span<const uint8_t> bytes);
  Status stage(const std::string& path, std::string_view text);
  // asset_content_hash() (FNV-1a) of what was staged for `path`; 0 if nothing.
  uint64_t staged_hash(const std::string& path) const;

  // Renames every staged file onto its target. Outputs never staged are
  // an internal error (every declared output must be written).
  Status commit();

 private:
  struct File {
    std::string path, option;
    TempFile temp;
    bool staged = false;
    uint64_t hash = 0;
  };
  std::vector<std::string> inputs_;
  std::vector<File> files_;
  std::vector<std::string> created_folders_;  // deepest last
  bool committed_ = false;
};

}  // namespace gait::cli
