// libFuzzer harness: the controller's inputs through the C API
// (bindings_c/include/gait.h): gait_controller_tick(), _tick_batch(),
// _reset() and _teleport() in any order, with NaN, infinities, huge,
// negative and ordinary values (encoding: fuzz_input.h; the same sequences
// as the C++ harness fuzz_controller_cpp.cpp), on controllers created from
// fuzzed descs (start pose, and max_substep / max_tick: setup bits 6, 7).
//
// Oracle, after every call:
// - a tick or teleport with a non-finite argument (or dt < 0) returns
//   GAIT_RESULT_INVALID_ARGUMENT and leaves the controller exactly as it was
//   (state and pose, byte for byte); every other call returns OK;
// - the state, the root and both poses are finite, the phase is in
//   [0, frame_count), a teleport lands exactly where asked and a reset
//   stands at the desc's start position;
// - the error buffer is NUL-terminated within its (sometimes tiny)
//   capacity, message_length is the full length and result is the code.
//
// The asset is the seed generator's controller.gait ($GAIT_FUZZ_ASSET, else
// the build's fuzz/seeds/controller.gait), loaded once with gait_asset_load.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_check.h"
#include "fuzz_input.h"
#include "gait.h"

namespace {

using gait::fuzz::require;

bool finite(float v) { return std::isfinite(v); }
bool finite_n(const float* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

struct Harness {
  gait_asset* asset = nullptr;
  gait_asset_info info{};
};

Harness load() {
  Harness h;
  const char* env = std::getenv("GAIT_FUZZ_ASSET");
  const std::string path = env && *env ? env : GAIT_FUZZ_DEFAULT_ASSET;
  gait_asset_load_desc desc{};
  desc.struct_size = sizeof desc;
  desc.path = path.c_str();
  char msg[512];
  gait_error err{msg, sizeof msg, 0, GAIT_RESULT_OK};
  if (gait_asset_load(&desc, &h.asset, &err) != GAIT_RESULT_OK)
    gait::fuzz::fail("cannot load the controller fuzz asset (target gait_fuzz_seeds writes it)",
                     msg);
  h.info.struct_size = sizeof h.info;
  require(gait_asset_get_info(h.asset, &h.info, nullptr) == GAIT_RESULT_OK, "gait_asset_get_info");
  return h;
}

// Everything observable about a controller, to compare before and after.
struct Observed {
  gait_controller_state state{};
  gait_transform root{};
  std::vector<gait_transform> local;
  std::vector<gait_mat4> model;
  bool operator==(const Observed& o) const {
    return std::memcmp(&state, &o.state, sizeof state) == 0 &&
           std::memcmp(&root, &o.root, sizeof root) == 0 && local.size() == o.local.size() &&
           std::memcmp(local.data(), o.local.data(), local.size() * sizeof(gait_transform)) == 0 &&
           model.size() == o.model.size() &&
           std::memcmp(model.data(), o.model.data(), model.size() * sizeof(gait_mat4)) == 0;
  }
};

Observed observe(const gait_controller* c, const Harness& h, const char* where) {
  const std::string w = where;
  Observed o;
  o.state.struct_size = sizeof o.state;
  require(gait_controller_get_state(c, &o.state, nullptr) == GAIT_RESULT_OK, "get_state", w);
  require(gait_controller_get_root(c, &o.root, nullptr) == GAIT_RESULT_OK, "get_root", w);
  const int32_t n = h.info.joint_count;
  o.local.resize(n);
  o.model.resize(n);
  int32_t count = -1;
  require(gait_controller_get_local_pose(c, o.local.data(), n, &count, nullptr) ==
                  GAIT_RESULT_OK && count == n,
          "get_local_pose", w);
  require(gait_controller_get_model_pose(c, o.model.data(), n, &count, nullptr) ==
                  GAIT_RESULT_OK && count == n,
          "get_model_pose", w);
  // The outputs are never NaN or infinite.
  const gait_controller_state& s = o.state;
  require(finite(s.position.x) && finite(s.position.z) && finite(s.path_heading) &&
              finite(s.facing) && finite(s.speed) && finite(s.stopping_distance) &&
              finite(s.quality) && finite(s.params.turn) && finite(s.params.stride) &&
              finite(s.params.facing) && finite(s.params.cadence),
          "non-finite controller state", w);
  require(s.speed >= 0.0f && s.stopping_distance >= 0.0f, "negative speed or distance", w);
  require(s.cycle_phase >= 0.0f && s.cycle_phase < static_cast<float>(h.info.frame_count),
          "cycle_phase outside [0, frame_count)", w + ": " + std::to_string(s.cycle_phase));
  for (const gait_foot_state& f : s.feet)
    require(finite_n(f.ankle_position, 3) && finite_n(f.lock_position, 3) &&
                finite(f.ik_residual) && f.ik_residual >= 0.0f && f.contact >= 0.0f &&
                f.contact <= 1.0f && f.contact_part >= GAIT_FOOT_CONTACT_NONE &&
                f.contact_part <= GAIT_FOOT_CONTACT_TOE,
            "bad foot state", w);
  require(finite_n(o.root.translation, 3) && finite_n(o.root.rotation, 4) &&
              finite_n(o.root.scale, 3),
          "non-finite root", w);
  for (const gait_transform& t : o.local)
    require(finite_n(t.translation, 3) && finite_n(t.rotation, 4) && finite_n(t.scale, 3),
            "non-finite local pose", w);
  for (const gait_mat4& m : o.model) require(finite_n(m.m, 16), "non-finite model pose", w);
  return o;
}

// An error buffer whose capacity the input chooses (0, tiny or roomy), and
// the checks of what a call wrote into it.
struct ErrorBuffer {
  char text[256];
  gait_error err{};
  // choice: bits 0-1 capacity 256, 0, 1 or 7 bytes; bit 2 a NULL message.
  explicit ErrorBuffer(unsigned choice) {
    static constexpr size_t kCapacity[4] = {sizeof text, 0, 1, 7};
    std::memset(text, 'X', sizeof text);
    err.message = choice & 4 ? nullptr : text;
    err.message_capacity = err.message ? kCapacity[choice & 3] : 0;
  }
  void check(gait_result r, const char* where) const {
    require(err.result == r, "gait_error.result is not the returned code", where);
    if (!err.message || err.message_capacity == 0) return;
    const size_t len = strnlen(text, err.message_capacity);
    require(len < err.message_capacity, "error message not NUL-terminated within capacity",
            where);
    require(len <= err.message_length, "message_length shorter than the text", where);
    require(r != GAIT_RESULT_OK || err.message_length == 0, "message on success", where);
    require(r == GAIT_RESULT_OK || err.message_length > 0, "empty message on failure", where);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const Harness h = load();
  gait::fuzz::ByteReader in(data, size);
  const uint8_t setup_byte = in.byte();
  const gait::fuzz::Setup setup = gait::fuzz::decode_setup(setup_byte);
  gait_controller_desc desc{};
  desc.struct_size = sizeof desc;
  desc.asset = h.asset;
  desc.mode = static_cast<gait_controller_mode>(setup.mode);
  desc.max_speed = setup.max_speed;
  desc.max_substep = setup.max_substep;
  desc.max_tick = setup.max_tick;
  if (setup_byte & 64) {
    // A fuzzed start pose: create must refuse a non-finite one.
    desc.start_position.x = in.f32();
    desc.start_position.z = in.f32();
    desc.start_heading = in.f32();
  }
  bool timing_ok = true;
  if (setup_byte & 128) {
    // Fuzzed timing settings: create refuses what it cannot bound (0 means
    // the default); whatever it accepts must tick in bounded time.
    desc.max_substep = in.f32();
    desc.max_tick = in.f32();
    timing_ok = finite(desc.max_substep) && finite(desc.max_tick) && desc.max_substep >= 0.0f &&
                desc.max_tick >= 0.0f;
  }
  gait_controller* c = nullptr;
  {
    ErrorBuffer e(0);
    const gait_result r = gait_controller_create(&desc, &c, &e.err);
    e.check(r, "create");
    const bool start_ok = finite(desc.start_position.x) && finite(desc.start_position.z) &&
                          finite(desc.start_heading);
    if (!start_ok || !timing_ok) {
      require(r == GAIT_RESULT_INVALID_ARGUMENT && c == nullptr,
              "create with a non-finite start pose or timing not refused");
      return 0;
    }
    if (setup_byte & 128) {
      if (r != GAIT_RESULT_OK) {  // out of the documented bounds
        require(r == GAIT_RESULT_INVALID_ARGUMENT && c == nullptr, "create: wrong refusal", e.text);
        return 0;
      }
    }
    require(r == GAIT_RESULT_OK && c != nullptr, "create failed", e.text);
  }
  observe(c, h, "create");

  for (int op_count = 0; op_count < gait::fuzz::kMaxOps && !in.empty(); ++op_count) {
    const uint8_t op_byte = in.byte();
    const int op = op_byte % 4;
    ErrorBuffer e(op_byte >> 2);
    if (op == static_cast<int>(gait::fuzz::Op::kReset)) {
      const gait_result r = gait_controller_reset(c, &e.err);
      e.check(r, "reset");
      require(r == GAIT_RESULT_OK, "reset failed");
      const Observed o = observe(c, h, "reset");
      require(o.state.locomotion == GAIT_LOCOMOTION_STANDING, "reset: not standing");
      require(o.state.position.x == desc.start_position.x &&
                  o.state.position.z == desc.start_position.z,
              "reset: not at the start position");
    } else if (op == static_cast<int>(gait::fuzz::Op::kTeleport)) {
      const gait_vec2 p{in.f32(), in.f32()};
      const float heading = in.f32();
      const Observed before = observe(c, h, "before teleport");
      const gait_result r = gait_controller_teleport(c, p, heading, &e.err);
      e.check(r, "teleport");
      if (finite(p.x) && finite(p.z) && finite(heading)) {
        require(r == GAIT_RESULT_OK, "teleport with finite input failed", e.text);
        const Observed o = observe(c, h, "teleport");
        require(o.state.position.x == p.x && o.state.position.z == p.z,
                "teleport: not where asked");
      } else {
        require(r == GAIT_RESULT_INVALID_ARGUMENT, "teleport with non-finite input not refused");
        require(observe(c, h, "refused teleport") == before, "refused teleport changed the state");
      }
    } else {
      gait_tick_input t{};
      t.dt = in.f32();
      t.velocity.x = in.f32();
      t.velocity.z = in.f32();
      t.heading = in.f32();
      const Observed before = observe(c, h, "before tick");
      gait_result r;
      if (op == 0) {
        r = gait_controller_tick(c, &t, &e.err);
      } else {
        gait_result result = GAIT_RESULT_INTERNAL;
        r = gait_controller_tick_batch(&c, &t, 1, &result, &e.err);
        require(result == r, "tick_batch: results[0] differs from the returned code");
      }
      e.check(r, "tick");
      if (finite(t.dt) && t.dt >= 0.0f && finite(t.velocity.x) && finite(t.velocity.z) &&
          finite(t.heading)) {
        require(r == GAIT_RESULT_OK, "tick with valid input failed", e.text);
        const Observed o = observe(c, h, "tick");
        const float max_tick = desc.max_tick > 0.0f ? desc.max_tick : 0.5f;
        require(o.state.last_tick_clamped == (t.dt > max_tick ? 1 : 0), "last_tick_clamped wrong");
      } else {
        require(r == GAIT_RESULT_INVALID_ARGUMENT, "tick with invalid input not refused");
        require(observe(c, h, "refused tick") == before, "refused tick changed the state");
      }
    }
  }
  gait_controller_destroy(c);
  return 0;
}
