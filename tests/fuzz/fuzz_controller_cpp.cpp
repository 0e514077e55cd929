// libFuzzer harness: the Controller's inputs through the C++ API
// (gait/runtime/controller.h): tick(dt, velocity, heading), reset() and
// teleport() in any order, with NaN, infinities, huge, negative and ordinary
// values (encoding: fuzz_input.h). The C API harness (fuzz_controller_c.cpp)
// drives the same sequences through bindings_c/include/gait.h.
//
// Oracle, after every call:
// - a tick or teleport with a non-finite argument (or dt < 0) is refused
//   with kInvalidArgument and changes nothing; any other call succeeds;
// - no output is ever NaN or infinite (fuzz_controller_check.h), the phase
//   stays in [0, N), a teleport puts the character exactly where asked and a
//   reset puts it standing at the origin.
//
// The asset is the small bake the seed generator writes
// ($GAIT_FUZZ_ASSET, else the build's fuzz/seeds/controller.gait).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "fuzz_check.h"
#include "fuzz_controller_check.h"
#include "fuzz_input.h"
#include "gait/runtime/asset_file.h"
#include "gait/runtime/controller.h"
#include "gait/runtime/param_index.h"

namespace {

using gait::fuzz::require;

std::shared_ptr<const gait::ParamIndex> load_index() {
  const char* env = std::getenv("GAIT_FUZZ_ASSET");
  const std::string path = env && *env ? env : GAIT_FUZZ_DEFAULT_ASSET;
  auto asset = gait::load_motion_asset(path);
  if (!asset.ok())
    gait::fuzz::fail("cannot load the controller fuzz asset (build target fuzz_seeds writes it)",
                     asset.status().to_string());
  auto index = gait::ParamIndex::build(*asset);
  if (!index.ok()) gait::fuzz::fail("cannot index the fuzz asset", index.status().to_string());
  return *index;
}

struct Snapshot {
  gait::Vec2 position;
  float heading, phase, quality;
  gait::DeformParams params;
  gait::LocomotionState state;
  gait::Transform root;

  explicit Snapshot(const gait::Controller& c)
      : position(c.position()),
        heading(c.path_heading()),
        phase(c.cycle_frame()),
        quality(c.quality()),
        params(c.params()),
        state(c.state()),
        root(c.root_transform()) {}
  bool operator==(const Snapshot& o) const {
    return position == o.position && heading == o.heading && phase == o.phase &&
           quality == o.quality && params.turn == o.params.turn &&
           params.stride == o.params.stride && params.facing == o.params.facing &&
           params.cadence == o.params.cadence && state == o.state &&
           root.translation == o.root.translation && root.rotation == o.root.rotation;
  }
};

bool finite(float v) { return std::isfinite(v); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::shared_ptr<const gait::ParamIndex> index = load_index();
  gait::fuzz::ByteReader in(data, size);
  gait::ControllerSettings settings;
  const uint8_t setup = in.byte();
  gait::fuzz::apply_setup(setup, &settings);
  auto created = gait::Controller::create(index, settings);
  require(created.ok(), "Controller::create", created.status().to_string());
  gait::Controller& c = **created;
  gait::fuzz::check_controller(c, "create");
  if (setup & 64) {
    // The C API's start pose; here a teleport right after creation.
    const float x = in.f32(), z = in.f32(), heading = in.f32();
    if (!c.teleport(gait::Vec2(x, z), heading).ok()) return 0;
    gait::fuzz::check_controller(c, "start teleport");
  }
  if (setup & 128) {  // the C harness's timing settings: same layout, unused here
    in.f32();
    in.f32();
  }

  for (int op_count = 0; op_count < gait::fuzz::kMaxOps && !in.empty(); ++op_count) {
    const int op = in.byte() % 4;
    if (op == static_cast<int>(gait::fuzz::Op::kReset)) {
      c.reset();
      require(c.state() == gait::LocomotionState::kStanding, "reset: not standing");
      require(c.position() == gait::Vec2(0.0f), "reset: not at the origin");
      gait::fuzz::check_controller(c, "reset");
    } else if (op == static_cast<int>(gait::fuzz::Op::kTeleport)) {
      const float x = in.f32(), z = in.f32(), heading = in.f32();
      const Snapshot before(c);
      const gait::Status s = c.teleport(gait::Vec2(x, z), heading);
      if (finite(x) && finite(z) && finite(heading)) {
        require(s.ok(), "teleport with finite input failed", s.to_string());
        require(c.position() == gait::Vec2(x, z), "teleport: not where asked");
        gait::fuzz::check_controller(c, "teleport");
      } else {
        require(s.code() == gait::StatusCode::kInvalidArgument,
                "teleport with non-finite input not refused", s.to_string());
        require(Snapshot(c) == before, "refused teleport changed the state");
      }
    } else {
      const float dt = in.f32(), vx = in.f32(), vz = in.f32(), heading = in.f32();
      const Snapshot before(c);
      gait::TickReport report;
      const gait::Status s = c.tick(dt, gait::Vec2(vx, vz), heading, &report);
      if (finite(dt) && dt >= 0.0f && finite(vx) && finite(vz) && finite(heading)) {
        require(s.ok(), "tick with valid input failed", s.to_string());
        require(report.clamped == (dt > settings.max_tick), "tick: clamped flag wrong");
        gait::fuzz::check_controller(c, "tick");
      } else {
        require(s.code() == gait::StatusCode::kInvalidArgument,
                "tick with invalid input not refused", s.to_string());
        require(Snapshot(c) == before, "refused tick changed the state");
      }
    }
  }
  return 0;
}
