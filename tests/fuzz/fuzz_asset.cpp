// libFuzzer harness: read_motion_asset() on arbitrary bytes
// (gait/runtime/asset_file.h), then the run time on whatever it accepts.
//
// Each input is read twice: as it is (so the header, size and hash checks
// are fuzzed) and "resealed", with the header's payload size and content
// hash recomputed, so that mutations reach the payload parser instead of
// all failing the hash.
//
// Oracle:
// - an error is kCorrupt or kUnsupported with a message naming the source;
// - an accepted file is canonical: serialize_motion_asset() of the result
//   gives back exactly the bytes read (asset_file.h; the unit test
//   AnyResealedByteEditIsRejectedOrCanonical checks single-byte edits);
// - an accepted asset is safe to run: a ParamIndex over it and a Controller
//   ticking on it never crash and never put a NaN or inf in their outputs.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "fuzz_check.h"
#include "fuzz_controller_check.h"
#include "gait/offline/asset_writer.h"
#include "gait/runtime/asset_file.h"
#include "gait/runtime/controller.h"
#include "gait/runtime/param_index.h"

namespace {

constexpr char kSource[] = "fuzz.gait";

void run_asset(std::shared_ptr<const gait::MotionAsset> asset) {
  gait::Result<std::shared_ptr<const gait::ParamIndex>> index = gait::ParamIndex::build(asset);
  if (!index.ok()) {
    // No qualifying sample is the one way an accepted asset has no index.
    gait::fuzz::require(index.status().code() == gait::StatusCode::kNotFound,
                        "ParamIndex::build failed on a loaded asset",
                        index.status().to_string());
    return;
  }
  // Coarse substeps keep this cheap; the controller harness fuzzes the
  // default ones.
  gait::ControllerSettings settings;
  settings.max_substep = 0.05f;
  gait::Result<std::unique_ptr<gait::Controller>> c = gait::Controller::create(*index, settings);
  gait::fuzz::require(c.ok(), "Controller::create failed on a loaded asset",
                      c.status().to_string());
  gait::Controller& ctl = **c;
  gait::fuzz::check_controller(ctl, "after create");
  // Walk forward, turn, stop: a few ticks cover the phases and the locks.
  const struct {
    float dt, vx, vz, heading;
  } ticks[] = {{0.1f, 0.0f, 1.2f, 0.0f}, {0.25f, 0.8f, 0.8f, 0.8f}, {0.5f, 0.0f, 0.0f, 0.8f}};
  for (const auto& t : ticks) {
    const gait::Status s = ctl.tick(t.dt, gait::Vec2(t.vx, t.vz), t.heading);
    gait::fuzz::require(s.ok(), "tick with valid input failed", s.to_string());
    gait::fuzz::check_controller(ctl, "after tick");
  }
}

void read_one(std::span<const uint8_t> bytes) {
  gait::Result<std::shared_ptr<const gait::MotionAsset>> r =
      gait::read_motion_asset(bytes, kSource);
  if (!r.ok()) {
    gait::fuzz::check_error(r.status(), kSource,
                            {gait::StatusCode::kCorrupt, gait::StatusCode::kUnsupported});
    return;
  }
  gait::fuzz::require(*r != nullptr, "accepted asset is null");
  const std::vector<uint8_t> again = gait::serialize_motion_asset(**r);
  gait::fuzz::require(again.size() == bytes.size() &&
                          std::memcmp(again.data(), bytes.data(), bytes.size()) == 0,
                      "accepted file is not canonical (serialize(read(b)) != b)");
  run_asset(*r);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> bytes(data, size);
  read_one(bytes);
  if (size >= gait::kAssetHeaderSize) {
    std::vector<uint8_t> sealed(data, data + size);
    const uint64_t payload = size - gait::kAssetHeaderSize;
    const uint64_t hash = gait::asset_content_hash(
        std::span<const uint8_t>(sealed).subspan(gait::kAssetHeaderSize));
    for (int k = 0; k < 8; ++k) {
      sealed[gait::kAssetPayloadSizeOffset + k] = static_cast<uint8_t>(payload >> (8 * k));
      sealed[gait::kAssetHashOffset + k] = static_cast<uint8_t>(hash >> (8 * k));
    }
    if (sealed != std::vector<uint8_t>(data, data + size)) read_one(sealed);
  }
  return 0;
}
