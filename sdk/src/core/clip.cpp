#include "gait/core/clip.h"

#include <cmath>

namespace gait {

Status Clip::validate() const {
  if (!(fps > 0.0f) || !std::isfinite(fps))
    return {StatusCode::kInvalidArgument,
            "clip frame rate must be positive, got " + std::to_string(fps)};
  if (frame_count <= 0 || joint_count <= 0)
    return {StatusCode::kInvalidArgument, "clip has no frames or no joints"};
  if (locals.size() != static_cast<size_t>(frame_count) * joint_count)
    return {StatusCode::kInvalidArgument,
            "clip holds " + std::to_string(locals.size()) +
                " transforms, expected frames x joints = " +
                std::to_string(static_cast<size_t>(frame_count) * joint_count)};
  return Status::Ok();
}

Status Clip::sample(float time, std::span<Transform> out, ClipWrap wrap) const {
  if (out.size() != static_cast<size_t>(joint_count))
    return {StatusCode::kInvalidArgument,
            "output holds " + std::to_string(out.size()) + " joints, clip has " +
                std::to_string(joint_count)};
  if (frame_count <= 0) return {StatusCode::kInvalidArgument, "empty clip"};
  if (!std::isfinite(time))
    return {StatusCode::kInvalidArgument, "sample time is not finite"};
  float f = time * fps;
  int i0 = 0, i1 = 0;
  float t = 0.0f;
  if (wrap == ClipWrap::kLoop) {
    f = std::fmod(f, static_cast<float>(frame_count));
    if (f < 0.0f) f += frame_count;
    i0 = static_cast<int>(f);
    if (i0 >= frame_count) i0 = frame_count - 1;
    t = f - i0;
    i1 = (i0 + 1) % frame_count;
  } else {
    const float last = static_cast<float>(frame_count - 1);
    f = f < 0.0f ? 0.0f : (f > last ? last : f);
    i0 = static_cast<int>(f);
    i1 = i0 + 1 < frame_count ? i0 + 1 : i0;
    t = f - i0;
  }
  const auto a = frame(i0);
  const auto b = frame(i1);
  for (int j = 0; j < joint_count; ++j) out[j] = lerp(a[j], b[j], t);
  return Status::Ok();
}

}  // namespace gait
