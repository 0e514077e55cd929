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

// Serializes, checks that the bytes load back (so a written file is always
// loadable), and writes them to `path` through a temporary file beside it, so
// an existing file is replaced only by a complete one.
// Errors: kInvalidArgument when the asset would not load back (e.g. a
// non-finite local transform or sample value, or a joint name longer than
// kMaxJointNameBytes); the message says why. kIoError when the OS refuses
// the write (missing directory, permissions, disk full).
Status write_motion_asset(const MotionAsset& asset, const std::string& path);

}  // namespace gait
