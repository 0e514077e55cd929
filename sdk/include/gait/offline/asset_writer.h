// Writes a MotionAsset as a `.gait` file (layout: gait/runtime/asset_file.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gait/core/status.h"
#include "gait/runtime/motion_asset.h"

namespace gait {

// The whole file (header and payload) as bytes. Deterministic: the same
// asset always gives the same bytes.
std::vector<uint8_t> serialize_motion_asset(const MotionAsset& asset);

// serialize_motion_asset(), checked to load back (so a written file is
// always loadable); `name` is used in messages. Errors: kInvalidArgument
// when the asset would not load back (e.g. a non-finite local transform or
// sample value, or a joint name longer than kMaxJointNameBytes); the
// message says why.
Result<std::vector<uint8_t>> encode_motion_asset(const MotionAsset& asset,
                                                 const std::string& name);

// encode_motion_asset(), written to `path` by write_file_replacing()
// (output_file.h): an existing regular file (or the one a symbolic link
// leads to) is replaced only by a complete one; devices, FIFOs and folders
// are refused. Errors: those of encode_motion_asset(); kInvalidArgument for
// an empty path; kIoError when the target is not a regular file or the OS
// refuses the write (missing directory, permissions, disk full).
Status write_motion_asset(const MotionAsset& asset, const std::string& path);

}  // namespace gait
