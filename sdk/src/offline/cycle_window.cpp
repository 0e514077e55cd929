// Which source frames become the cycle (cycle_steps.h): a window [a, a+P]
// whose ends match, or the whole take as a loop.
#include <algorithm>
#include <cmath>
#include <vector>

#include "cycle_steps.h"

namespace gait::cycle_steps {
namespace {

// Largest joint distance (m) between the features of frames a and b.
float pose_distance(const Features& f, int a, int b) {
  float d = 0.0f;
  const Vec3* pa = f.frame(a);
  const Vec3* pb = f.frame(b);
  for (int j = 0; j < f.joints; ++j) d = std::max(d, glm::length(pa[j] - pb[j]));
  return d;
}

// Largest joint distance (m) between frame `first` and frame `last`
// extrapolated by one frame: the seam of the take played as a loop.
float pose_distance_to_extrapolated(const Features& f, int last, int first) {
  float d = 0.0f;
  const Vec3* p1 = f.frame(last);
  const Vec3* p0 = f.frame(last - 1);
  const Vec3* pf = f.frame(first);
  for (int j = 0; j < f.joints; ++j)
    d = std::max(d, glm::length(2.0f * p1[j] - p0[j] - pf[j]));
  return d;
}

}  // namespace

// Choose the cycle: a window [a, a+P] whose ends match (P frames), or the
// whole clip as a loop (with or without a duplicated last frame). In a
// take longer than a few cycles the window must come from its steady walk:
// a standing start, a hesitation or a stop matches itself best of all (a
// still pose repeats exactly), so the seam alone would pick it.
CycleWindow choose_cycle_window(const SourceTake& take) {
  const int f_count = take.frames, first = take.first, period_estimate = take.period_estimate;
  const float dt = take.dt;
  const LegMap& legs = *take.legs;
  const Features& feat = take.features;
  const std::vector<bool>* contact_src = take.contact;
  auto P = [&take](int f, int joint) -> const Vec3& { return take.pos(f, joint); };
  using Mode = CycleWindow::Mode;
  Mode mode = Mode::kWrap;
  int best_a = 0, best_p = f_count;
  float best_seam = 1e9f;
  const bool multi_cycle = period_estimate > 0 && period_estimate < 0.8f * f_count;
  std::vector<CycleCandidate> candidates;
  float peak_speed = 0.0f;
  std::string selection = "the whole clip is one cycle";
  if (multi_cycle) {
    const int pmin = std::max(8, static_cast<int>(0.8f * period_estimate));
    const int pmax = std::min(f_count - 2, static_cast<int>(1.2f * period_estimate));
    // Per start frame, the period whose seam matches best.
    struct Start {
      int p = 0;
      float score = 1e9f, seam = 1e9f;
    };
    std::vector<Start> starts(f_count);
    for (int p = pmin; p <= pmax; ++p)
      for (int a = 0; a + p + 1 < f_count; ++a) {
        const float d0 = pose_distance(feat, a, a + p);
        const float score = d0 + pose_distance(feat, a + 1, a + p + 1);
        if (score < starts[a].score) starts[a] = {p, score, d0};
      }
    auto window_speed = [&](int a, int p) {
      return glm::length(xz(P(a + p, legs.hips) - P(a, legs.hips))) / (p * dt);
    };
    // The take's peak walking speed: the fastest one-period window.
    for (int a = 0; a + period_estimate < f_count; ++a)
      peak_speed = std::max(peak_speed, window_speed(a, period_estimate));
    // Candidates: the starts whose seam is the best within a quarter period
    // either side (one per phase of each step, not every frame).
    const int half_width = std::max(1, period_estimate / 4);
    for (int a = 0; a < f_count; ++a) {
      if (starts[a].p == 0) continue;
      bool local_min = true;
      for (int b = std::max(0, a - half_width); b <= std::min(f_count - 1, a + half_width) && local_min;
           ++b)
        if (b != a && starts[b].p != 0 &&
            (starts[b].score < starts[a].score || (starts[b].score == starts[a].score && b < a)))
          local_min = false;
      if (!local_min) continue;
      CycleCandidate c;
      c.source_first = first + a;
      c.source_last = first + a + starts[a].p;
      c.speed_mps = window_speed(a, starts[a].p);
      c.seam_error = starts[a].seam;
      c.seam_score = starts[a].score;
      // The feet over the window: a walk has each foot on the ground and in
      // the air, both down at once in a double support, and each alone on
      // the ground in turn (single support); no time with both feet up.
      int both = 0, none = 0, only[kSideCount] = {0, 0}, down[kSideCount] = {0, 0};
      for (int f = a; f < a + starts[a].p; ++f) {
        const bool l = contact_src[0][f], r = contact_src[1][f];
        both += l && r;
        none += !l && !r;
        only[0] += l && !r;
        only[1] += r && !l;
        down[0] += l;
        down[1] += r;
      }
      const float frames = static_cast<float>(starts[a].p);
      c.double_support_fraction = both / frames;
      // Steady: at half the peak speed or more, and neither speeding up nor
      // slowing down (its two halves, one step each, within 20 %).
      const int half = starts[a].p / 2;
      const float v0 = window_speed(a, half), v1 = window_speed(a + half, starts[a].p - half);
      c.speed_change = c.speed_mps > 0.0f ? std::abs(v1 - v0) / c.speed_mps : 0.0f;
      c.steady = c.speed_mps >= 0.5f * peak_speed && c.speed_change <= 0.2f;
      c.walking = both > 0 && only[0] > 0 && only[1] > 0 && down[0] < starts[a].p &&
                  down[1] < starts[a].p && none <= 0.15f * frames;
      if (c.speed_mps < 0.5f * peak_speed)
        c.rejected = "slower than half the peak walking speed";
      else if (!c.steady)
        c.rejected = "speeding up or slowing down";
      else if (!c.walking)
        c.rejected = both == 0 ? "no double support"
                     : (down[0] == starts[a].p || down[1] == starts[a].p)
                         ? "a foot never leaves the ground"
                     : (only[0] == 0 || only[1] == 0) ? "the feet do not alternate"
                                                     : "both feet in the air too long";
      candidates.push_back(c);
    }
    // The lowest seam among the steady walking windows; failing any, among
    // the steady ones, then those at half the peak speed; then of all.
    int chosen = -1;
    for (int pass = 0; pass < 4 && chosen < 0; ++pass) {
      for (int k = 0; k < static_cast<int>(candidates.size()); ++k) {
        const CycleCandidate& c = candidates[k];
        const bool fast = c.speed_mps >= 0.5f * peak_speed;
        const bool ok = pass == 0   ? c.steady && c.walking
                        : pass == 1 ? c.steady
                        : pass == 2 ? fast
                                    : true;
        if (ok && (chosen < 0 || c.seam_score < candidates[chosen].seam_score)) chosen = k;
      }
      static const char* const kRule[4] = {
          "the lowest seam among the steady walking windows",
          "no window has a walk's foot pattern: the lowest seam among the steady windows",
          "no window walks steadily: the lowest seam among those at half the peak speed or more",
          "the lowest seam (no window reaches half the peak speed)"};
      if (chosen >= 0) selection = kRule[pass];
    }
    if (chosen >= 0) {
      candidates[chosen].chosen = true;
      best_a = candidates[chosen].source_first - first;
      best_p = candidates[chosen].source_last - candidates[chosen].source_first;
      best_seam = candidates[chosen].seam_error;
      mode = Mode::kWindow;
    }
  }
  if (mode != Mode::kWindow) {
    const float dup = pose_distance(feat, f_count - 1, 0);
    const float wrap = pose_distance_to_extrapolated(feat, f_count - 1, 0);
    best_a = 0;
    if (dup <= wrap) {
      mode = Mode::kWindow;  // frame f_count-1 is frame 0 again: drop it
      best_p = f_count - 1;
      best_seam = dup;
    } else {
      mode = Mode::kWrap;
      best_p = f_count;
      best_seam = wrap;
    }
  }
  return {mode, best_a, best_p, best_seam, peak_speed, std::move(selection), std::move(candidates)};
}

}  // namespace gait::cycle_steps
