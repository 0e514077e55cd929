#include "foot_timing.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gait {
namespace {

// Where g crosses zero between frames i and i + 1 (g[i] and g[i + 1] of
// opposite signs), as a fraction of the frame.
float crossing(float gi, float gj) {
  const float d = gi - gj;
  return d != 0.0f ? std::clamp(gi / d, 0.0f, 1.0f) : 0.5f;
}

}  // namespace

void derive_foot_timing(const Cycle& c, std::span<const Transform> model,
                        const LegGeometry legs[kSideCount], FootTimeline timelines[kSideCount],
                        FootStand stands[kSideCount]) {
  const int n = c.frame_count;
  const int j = c.joint_count();
  auto at = [&](int f, int joint) -> const Transform& {
    return model[static_cast<size_t>(((f % n) + n) % n) * j + static_cast<size_t>(joint)];
  };
  for (int s = 0; s < kSideCount; ++s) {
    const LegJoints& l = c.legs.legs[s];
    const int tip = legs[s].tip != kNoJoint ? legs[s].tip : l.foot;
    FootStand& st = stands[s];
    st.lowest_ankle = st.lowest_tip = 1e9f;
    for (int f = 0; f < n; ++f) {
      st.lowest_ankle = std::min(st.lowest_ankle, at(f, l.foot).translation.y);
      st.lowest_tip = std::min(st.lowest_tip, at(f, tip).translation.y);
    }
    FootTimeline& t = timelines[s];
    // Flying runs from flight_start for `flying` frames (to stance_start).
    int flying = ((t.stance_start - t.flight_start) % n + n) % n;
    if (flying == 0) flying = n;
    // g(f) > 0: ankle and toe both above kNearGround; sampled from the first
    // Flying frame to the first Landing frame.
    std::vector<float> g(static_cast<size_t>(flying) + 1);
    for (int i = 0; i <= flying; ++i) {
      const int f = t.flight_start + i;
      g[static_cast<size_t>(i)] =
          std::min(at(f, l.foot).translation.y - st.lowest_ankle,
                   at(f, tip).translation.y - st.lowest_tip) -
          kNearGround;
    }
    float end = -1.0f;
    for (int i = flying; i >= 0 && end < 0.0f; --i)
      if (g[static_cast<size_t>(i)] > 0.0f)
        end = i == flying ? static_cast<float>(flying)
                          : i + crossing(g[static_cast<size_t>(i)], g[static_cast<size_t>(i + 1)]);
    // A foot that never clears the ground (a shuffle), or only briefly:
    // the window is at least a quarter of Flying.
    end = std::clamp(end, 0.25f * flying, static_cast<float>(flying));
    t.swing_end = std::fmod(t.flight_start + end, static_cast<float>(n));
    // Passing: the ankle's forward (z) place crosses the other foot's.
    const int o = c.legs.legs[1 - s].foot;
    float pass = 0.5f * flying;
    for (int i = 0; i < flying; ++i) {
      const float d0 = at(t.flight_start + i, l.foot).translation.z -
                       at(t.flight_start + i, o).translation.z;
      const float d1 = at(t.flight_start + i + 1, l.foot).translation.z -
                       at(t.flight_start + i + 1, o).translation.z;
      if (d0 < 0.0f && d1 >= 0.0f) {
        pass = i + crossing(d0, d1);
        break;
      }
    }
    // A stop ends here with the other foot planted flat: the nearest frame
    // of this flight (the passing itself if it will do) where the other
    // foot is Supporting; a clip whose feet are never so (no such frame)
    // keeps the passing.
    auto other_supports = [&](float into) {
      const int f = (t.flight_start + static_cast<int>(std::floor(into))) % n;
      return c.phases[1 - s][static_cast<size_t>(f)] == FootPhase::kSupporting;
    };
    if (!other_supports(pass)) {
      float best = -1.0f;
      for (int i = 0; i < flying; ++i) {
        const float at = i + 0.5f;
        if (other_supports(at) && (best < 0.0f || std::abs(at - pass) < std::abs(best - pass)))
          best = at;
      }
      if (best >= 0.0f) pass = best;
    }
    t.passing = std::fmod(t.flight_start + pass, static_cast<float>(n));
    // The stand: lateral place and height of the ankle over its Supporting
    // frames, the foot's rotation in the middle of them.
    int supporting = ((t.depart_start - t.support_start) % n + n) % n;
    if (supporting == 0) supporting = 1;
    Vec3 sum(0.0f);
    for (int i = 0; i < supporting; ++i) sum += at(t.support_start + i, l.foot).translation;
    st.ankle = Vec3(sum.x / supporting, sum.y / supporting, 0.0f);
    st.rotation = at(t.support_start + supporting / 2, l.foot).rotation;
  }
}

}  // namespace gait
