#include "synthetic_cycle.h"

namespace gait::test {

Transform translated(float x, float y, float z) {
  Transform t;
  t.translation = Vec3(x, y, z);
  return t;
}

Cycle two_leg_cycle(int frames, float fps) {
  Cycle c;
  Skeleton& sk = c.skeleton;
  sk.names = {"hips",        "left_upper",  "left_lower", "left_foot", "left_toe",
              "right_upper", "right_lower", "right_foot", "right_toe"};
  sk.parents = {-1, 0, 1, 2, 3, 0, 5, 6, 7};
  sk.rest = {translated(0.0f, 0.9f, 0.0f),    translated(0.1f, -0.05f, 0.0f),
             translated(0.0f, -0.42f, 0.0f),  translated(0.0f, -0.42f, 0.0f),
             translated(0.0f, -0.05f, 0.12f), translated(-0.1f, -0.05f, 0.0f),
             translated(0.0f, -0.42f, 0.0f),  translated(0.0f, -0.42f, 0.0f),
             translated(0.0f, -0.05f, 0.12f)};
  c.legs.hips = 0;
  c.legs.legs[0] = {1, 2, 3, 4};
  c.legs.legs[1] = {5, 6, 7, 8};
  c.fps = fps;
  c.frame_count = frames;
  return c;
}

std::vector<FootPhase> phase_runs(int frames, int offset, int flying, int landing,
                                  int supporting) {
  std::vector<FootPhase> p(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    const int g = ((f - offset) % frames + frames) % frames;
    p[static_cast<size_t>(f)] = g < flying                        ? FootPhase::kFlying
                                : g < flying + landing            ? FootPhase::kLanding
                                : g < flying + landing + supporting ? FootPhase::kSupporting
                                                                    : FootPhase::kDeparting;
  }
  return p;
}

}  // namespace gait::test
