// The versioned binary asset file `.gait`: format constants and the loader.
// Engines load baked assets at run time with load_motion_asset(); the offline
// layer writes them (gait/offline/asset_writer.h).
//
// Layout of versions 2 and 3. Every number is little-endian and fixed-width; floats
// are IEEE-754 binary32 stored by bit pattern, so a round trip is bit-exact.
//
//   header (kAssetHeaderSize = 28 bytes)
//     [0]  tag            4 bytes  'G' 'A' 'I' 'T'
//     [4]  version        u32      kAssetVersion
//     [8]  flags          u32      0 (no flag is defined in versions 2 and 3)
//     [12] payload size   u64      bytes after the header; the file ends there
//     [20] content hash   u64      asset_content_hash(payload)
//   payload
//     skeleton   joint count J u32 (>= 1)
//                J names: length u32 (1..kMaxJointNameBytes) + bytes (no NUL)
//                J parents i32 (-1 or an earlier joint)
//                J rest transforms
//     leg map    hips i32, then left and right: upper, lower, foot, toe i32
//                (toe may be -1)
//     fps        f32
//     frames     frame count N u32
//                N * J local transforms, frame-major
//                N + 1 root frames: x, z, yaw f32
//                phases u8 (FootPhase): N for the left foot, then N for the right
//     settings   QualitySettings, 10 f32 in declaration order
//     box        turn, stride, facing, cadence axes: min f32, max f32, count i32;
//                then refine_levels i32
//     samples    sample count S u32, then S records of 81 bytes:
//                params turn, stride, facing, cadence f32;
//                outcome speed_along, speed_across, turn_rate, facing_offset f32;
//                quality f32; reason u8 (DiscardReason); ik_error,
//                planted_drift, joint_jump, min_separation f32;
//                terms reach, continuity, clearance, timing f32 (each in
//                [0, 1]); ik_margin, joint_speed_ratio, swing_speed_ratio f32
//     backward   version 3 only: the backward walk's samples (the same box on
//                the cycle played in reverse, MotionAsset::backward()), as
//                the samples above: count B u32 (>= 1), then B records
//
// Version 3 is version 2 plus the backward samples; an asset without a
// backward walk is written as version 2, byte for byte as before, and both
// versions are read.
//   A transform is 10 f32: translation x y z, rotation x y z w, scale x y z.
//
// Every float in the file must be finite. A newer writer bumps the version;
// this loader refuses versions it does not know rather than guessing.
// Version 1 (samples of 53 bytes, 9 settings) is refused too, with
// kUnsupported and a request to rebake: its quality was 1 / (1 + IK error /
// threshold), which puts every valid sample in [0.5, 1], so a minimum quality
// would select other samples there than it does in a version-2 asset.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "gait/core/status.h"
#include "gait/runtime/motion_asset.h"

namespace gait {

inline constexpr char kAssetTag[4] = {'G', 'A', 'I', 'T'};
inline constexpr uint32_t kAssetVersion = 3;
// The oldest version read (older ones are refused with a request to rebake).
inline constexpr uint32_t kOldestAssetVersion = 2;

// Header layout (byte offsets from the start of the file).
inline constexpr size_t kAssetHeaderSize = 28;
inline constexpr size_t kAssetVersionOffset = 4;
inline constexpr size_t kAssetFlagsOffset = 8;
inline constexpr size_t kAssetPayloadSizeOffset = 12;
inline constexpr size_t kAssetHashOffset = 20;

// Longest joint name the format accepts (bytes).
inline constexpr uint32_t kMaxJointNameBytes = 1024;

// Loads a `.gait` file. Errors: kNotFound (no such file), kIoError (the OS
// refused the read, or the path is a directory), kCorrupt (bad tag, size,
// hash, count, enum, non-finite float, trailing bytes, or content that
// MotionAsset::create rejects), kUnsupported (a newer format version, or
// version 1). The
// message names the file, the byte offset and the field where it failed.
Result<std::shared_ptr<const MotionAsset>> load_motion_asset(const std::string& path);

// Same, from bytes in memory (a whole file: header and payload). Safe on any
// input: every count is checked against the bytes left before anything is
// allocated. `source_name` only labels the messages.
Result<std::shared_ptr<const MotionAsset>> read_motion_asset(
    std::span<const uint8_t> bytes, const std::string& source_name);

// FNV-1a, 64-bit, of the payload (the bytes after the header).
uint64_t asset_content_hash(std::span<const uint8_t> payload);

}  // namespace gait
