// Clip: local joint transforms at a fixed frame rate.
#pragma once

#include <span>
#include <vector>

#include "gait/core/math.h"
#include "gait/core/status.h"

namespace gait {

enum class ClipWrap {
  kClamp,  // times outside [0, (N-1)/fps] hold the first/last frame
  kLoop,   // the clip is a cycle of N frames; frame N is frame 0 again
};

struct Clip {
  float fps = 30.0f;
  int frame_count = 0;
  int joint_count = 0;
  // frame_count * joint_count local transforms, frame-major.
  std::vector<Transform> locals;

  std::span<const Transform> frame(int i) const {
    return {locals.data() + static_cast<size_t>(i) * joint_count,
            static_cast<size_t>(joint_count)};
  }
  std::span<Transform> frame(int i) {
    return {locals.data() + static_cast<size_t>(i) * joint_count,
            static_cast<size_t>(joint_count)};
  }
  // Seconds from the first to the last frame.
  float duration() const {
    return frame_count > 1 ? (frame_count - 1) / fps : 0.0f;
  }
  Status validate() const;
  // Interpolated locals at `time` seconds; `out` must hold joint_count.
  // Rotations are nlerped on the shortest arc, translations and scales lerped.
  Status sample(float time, std::span<Transform> out,
                ClipWrap wrap = ClipWrap::kClamp) const;
};

}  // namespace gait
