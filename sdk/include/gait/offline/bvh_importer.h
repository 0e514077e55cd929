// BVH (Biovision Hierarchy) importer: skeleton + one clip, converted to Gait's
// conventions (metres, Y up, right-handed).
//
// Grammar accepted: HIERARCHY, one or more ROOT blocks (extra roots become more
// roots), JOINT and End Site blocks, OFFSET x y z, CHANNELS n followed by n of
// {X,Y,Z}position / {X,Y,Z}rotation in any order and count (position channels
// are allowed on any joint), then MOTION, "Frames: n", "Frame Time: seconds"
// and one line of values per frame. Keywords and channel names are matched
// case-insensitively; CRLF line ends and a UTF-8 byte order mark are accepted.
//
// What comes out (Character, see character.h):
// - skeleton: joints in file order (parents first). Each End Site becomes a
//   joint "<Parent>_End" without channels (made unique with a numeric suffix
//   if that name is taken), so a foot keeps its tip without a toe joint. Rest
//   translation = OFFSET in metres, rest rotation = identity.
// - clip: fps = 1 / Frame Time. Local rotation = the product of the rotation
//   channels in the order listed ("Zrotation Xrotation Yrotation" gives
//   R = Rz * Rx * Ry acting on column vectors; degrees in the file). Local
//   translation = OFFSET, with each position channel replacing its component
//   (so a root's translation comes from its position channels).
// - name = file stem, source = path (or source_name), clip_name = "bvh", no mesh.
//
// Errors: malformed text is kParseError with "<source>:<line>: expected ...,
// got '...'" (truncation, wrong channel or value counts, non-numeric, NaN/inf
// or out-of-range numbers, unknown keywords or channel names, unbalanced
// braces, Frames: 0, Frame Time <= 0, unnamed or duplicate joints). A missing
// file is kNotFound, an unreadable one kIoError, bad options kInvalidArgument
// or kOutOfRange. Allocation is bounded by the size of the text: counts in
// the file are checked against the lines actually present before any storage
// is sized from them.
#pragma once

#include <string>
#include <string_view>

#include "gait/core/skeleton.h"
#include "gait/core/status.h"
#include "gait/offline/character.h"

namespace gait {

enum class UpAxis {
  kAuto,  // detect from the rest skeleton (see BvhImportOptions::up)
  kY,     // the file is Y-up: no conversion
  kZ,     // the file is Z-up: rotate -90 degrees about X (+Z becomes +Y)
};

struct BvhImportOptions {
  // Metres per file unit. 0 = detect with detect_bvh_scale(); otherwise it
  // must be positive and finite.
  float scale = 0.0f;
  // kAuto: the file is taken as Z-up when its rest skeleton extends along Z
  // (head above the hips along +Z, legs along -Z); otherwise as Y-up.
  UpAxis up = UpAxis::kAuto;
  // First file frame kept (0-based). -1 = auto: 0, or 1 when frame 0 is a
  // reference pose (near-zero rotations and far from frame 1), as CMU files
  // have.
  int first_frame = -1;
  // Last file frame kept (0-based, inclusive). -1 = the last frame.
  int last_frame = -1;
};

// Reads and parses a BVH file. kNotFound if `path` does not exist.
Result<Character> import_bvh(const std::string& path, const BvhImportOptions& options = {});

// Same from memory (used by the fuzzer); `source_name` names the text in
// error messages and gives Character::name (its stem) and ::source.
Result<Character> parse_bvh(std::string_view text, const std::string& source_name,
                            const BvhImportOptions& options = {});

// Metres per unit of a skeleton in file units (rest translations as read,
// any up axis). The leg (upper -> lower -> foot, found by structure with +Y or
// +Z up, whichever the legs stand along)
// is scaled to 0.9 m; when that lands within 30% of a recognizable unit
// (millimetres 0.001, centimetres 0.01, inches 0.0254, CMU units 0.056444 =
// (1/0.45) * 2.54 / 100, metres 1) the exact unit is returned instead. Without
// legs, the largest extent of the rest pose is scaled to a 1.7 m figure (then
// snapped likewise). Returns 1 for a degenerate skeleton (no extent at all).
float detect_bvh_scale(const Skeleton& raw_skeleton);

}  // namespace gait
