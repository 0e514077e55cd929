// Decoding of the controller harnesses' inputs: a little byte-code so that
// the fuzzer reaches NaN, infinities, huge and ordinary values equally easily
// (random float bit patterns are mostly huge or tiny). The seed generator
// (make_fuzz_seeds.cpp) writes the same encoding.
//
// Input = settings byte, then ops until the bytes run out:
//   op byte % 4: 0, 1 tick(dt, vx, vz, heading)   2 reset()
//                3 teleport(x, z, heading)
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
