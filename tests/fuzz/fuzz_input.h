// Decoding of the controller harnesses' inputs: a little byte-code so that
// the fuzzer reaches NaN, infinities, huge and ordinary values equally easily
// (random float bit patterns are mostly huge or tiny). The seed generator
// (make_fuzz_seeds.cpp) writes the same encoding.
//
// Input = setup byte, then up to kMaxOps ops until the bytes run out.
// Setup byte: bits 0-1 mode (0 Gait, 1 B0, 2 B1, 3 Gait), bit 2 max_speed
// 1.5 m/s (else none), bits 3-4 max_substep 1/60 (the default), 1/30, 0.1 or
// 0.25 s, bit 5 max_tick 0.1 s (else the default 0.5 s), bit 6: a start
// pose (x, z, heading: three floats) follows (the C API's desc start
// position; the C++ harness teleports there), bit 7: max_substep and
// max_tick (two floats) follow, replacing bits 3-5 (C harness only; the C++
// harness reads and ignores them). The coarser substeps are
// valid settings too, and keep long ticks cheap to fuzz.
// Ops:
//   op byte % 4: 0, 1 tick(dt, vx, vz, heading) (1 = gait_controller_tick_batch
//                in the C harness)   2 reset()   3 teleport(x, z, heading)
//   op byte >> 2: the C harness's error buffer (bits 0-1 capacity 256, 0, 1
//                or 7 bytes, bit 2 NULL message); the C++ harness ignores it
// and each float argument is a selector byte followed by its payload:
//   selector % 16:  0 raw IEEE bits (4 bytes)    1..6 int16 / 1000 (2 bytes)
//                   7 NaN   8 +inf   9 -inf      10 +-1e30 (sign: bit 4)
//                  11 +-FLT_MAX                  12 +-0
//                  13 +-smallest denormal        14 int16 (2 bytes)
//                  15 int8 * 1e6 (1 byte)
// A missing payload byte reads as 0.
#pragma once

#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

namespace gait::fuzz {

enum class FloatKind : uint8_t {
  kRaw = 0,
  kMilli = 1,  // 1..6
  kNan = 7,
  kPosInf = 8,
  kNegInf = 9,
  kHuge = 10,
  kFltMax = 11,
  kZero = 12,
  kDenormal = 13,
  kInt16 = 14,
  kMega = 15,
};

enum class Op : uint8_t { kTick = 0, kReset = 2, kTeleport = 3 };

// Ops per input: bounds the time of one execution (a 0.5 s tick at the
// default substep is 30 substeps).
inline constexpr int kMaxOps = 32;

// The controller settings a setup byte selects (the C harness maps the same
// fields onto gait_controller_desc).
struct Setup {
  int mode = 0;           // 0 Gait, 1 baseline B0, 2 baseline B1
  float max_speed = 0.0f;
  float max_substep = 1.0f / 60.0f;
  float max_tick = 0.5f;
};

inline Setup decode_setup(uint8_t b) {
  static constexpr float kSubsteps[4] = {1.0f / 60.0f, 1.0f / 30.0f, 0.1f, 0.25f};
  Setup s;
  s.mode = (b & 3) == 3 ? 0 : (b & 3);
  s.max_speed = (b & 4) ? 1.5f : 0.0f;
  s.max_substep = kSubsteps[(b >> 3) & 3];
  s.max_tick = (b & 32) ? 0.1f : 0.5f;
  return s;
}

class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool empty() const { return at_ >= size_; }
  uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  int16_t i16() {
    const uint16_t lo = byte(), hi = byte();
    return static_cast<int16_t>(lo | hi << 8);
  }
  float f32() {
    const uint8_t sel = byte();
    const bool neg = (sel & 16) != 0;
    const float sign = neg ? -1.0f : 1.0f;
    switch (sel % 16) {
      case 0: {
        uint32_t u = 0;
        for (int k = 0; k < 4; ++k) u |= static_cast<uint32_t>(byte()) << (8 * k);
        float f;
        std::memcpy(&f, &u, 4);
        return f;
      }
      case 7: return std::numeric_limits<float>::quiet_NaN();
      case 8: return std::numeric_limits<float>::infinity();
      case 9: return -std::numeric_limits<float>::infinity();
      case 10: return sign * 1e30f;
      case 11: return sign * FLT_MAX;
      case 12: return sign * 0.0f;
      case 13: return sign * std::numeric_limits<float>::denorm_min();
      case 14: return static_cast<float>(i16());
      case 15: return static_cast<float>(static_cast<int8_t>(byte())) * 1e6f;
      default: return static_cast<float>(i16()) / 1000.0f;  // 1..6
    }
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

}  // namespace gait::fuzz
