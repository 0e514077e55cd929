// Foot contacts and phases of cycle analysis (cycle_steps.h): the points of
// a foot that touch the ground, cleaning a contact signal, the four phases
// per foot on the closed cycle from heights and speeds, and the cycle's
// start in the middle of the right foot's flight.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "cycle_steps.h"
#include "gait/core/fk.h"

namespace gait::cycle_steps {

FootPoints foot_points(const Skeleton& s, const LegJoints& leg) {
  FootPoints fp;
  fp.joint[fp.count++] = leg.foot;
  int tip = leg.toe;
  if (tip == kNoJoint) {
    // No toe joint (e.g. Daz BVH): take the foot's first child, such as the
    // End Site the BVH importer keeps as "<foot>_End".
    for (int j = leg.foot + 1; j < s.joint_count(); ++j)
      if (s.parents[j] == leg.foot) {
        tip = j;
        break;
      }
  }
  if (tip != kNoJoint) fp.joint[fp.count++] = tip;
  return fp;
}

void clean_runs(std::vector<bool>& on, int min_len, bool circular) {
  const int n = static_cast<int>(on.size());
  auto pass = [&](bool value) {
    // Runs of `value` shorter than min_len are flipped.
    std::vector<bool> out = on;
    int i = 0;
    // For circular signals start at a boundary.
    int start = 0;
    if (circular) {
      while (start < n && on[start] == on[(start + n - 1) % n]) ++start;
      if (start == n) return;  // constant
    }
    while (i < n) {
      const int a = (start + i) % n;
      if (on[a] != value) {
        ++i;
        continue;
      }
      int len = 0;
      while (i + len < n && on[(start + i + len) % n] == value) ++len;
      const bool touches_edge = !circular && (i == 0 || i + len == n);
      if (len < min_len && !touches_edge)
        for (int k = 0; k < len; ++k) out[(start + i + k) % n] = !value;
      i += len;
    }
    on = out;
  };
  pass(true);
  pass(false);
}

namespace {

// The phases of one foot over a closed cycle, from heights and speeds.
struct FootSignals {
  std::vector<float> contact_h;  // min height of the foot's points (m)
  std::vector<float> ankle_h;
  std::vector<float> tip_h;      // = ankle_h without a tip point
  std::vector<float> speed;      // horizontal speed of the lowest point (m/s)
  std::vector<float> ankle_speed;
};

Status phases_for_foot(const FootSignals& sig, float leg, const CycleAnalysisOptions& o,
                       float fps, std::vector<FootPhase>* phases) {
  const int n = static_cast<int>(sig.contact_h.size());
  const float hc = o.contact_height * leg;
  const float vmax = *std::max_element(sig.speed.begin(), sig.speed.end());
  const float vc = o.contact_speed * vmax;
  std::vector<bool> contact(n);
  for (int i = 0; i < n; ++i) contact[i] = sig.contact_h[i] < hc && sig.speed[i] < vc;
  clean_runs(contact, std::max(2, static_cast<int>(std::lround(0.06f * fps))), true);
  // Keep the longest circular run: one stance per cycle.
  int best_start = -1, best_len = 0;
  for (int s = 0; s < n; ++s) {
    if (!contact[s] || contact[(s + n - 1) % n]) continue;
    int len = 0;
    while (len < n && contact[(s + len) % n]) ++len;
    if (len > best_len) best_len = len, best_start = s;
  }
  if (best_start < 0) {
    if (std::all_of(contact.begin(), contact.end(), [](bool b) { return b; }))
      return {StatusCode::kUnsupported,
              "the foot never leaves the ground: this clip does not look like a walk"};
    return {StatusCode::kUnsupported,
            "no ground contact found for a foot (its lowest point never stays within " +
                std::to_string(hc * 100.0f).substr(0, 4) +
                " cm of the ground while slow): this clip does not look like a walk"};
  }
  if (best_len < 3)
    return {StatusCode::kUnsupported, "a foot's ground contact lasts under 3 frames"};
  phases->assign(n, FootPhase::kFlying);
  const float flat_h = 0.35f * hc;   // toe (and heel) down: the foot is flat
  const float heel_h = 0.12f * hc;   // heel raised above its stance level
  const float settle_v = 0.08f * vmax;
  auto at = [&](int k) { return (best_start + k) % n; };
  int landing = 0;
  while (landing < best_len - 2) {
    const int i = at(landing);
    const bool flat = sig.tip_h[i] < flat_h && sig.ankle_h[i] < flat_h * 2.0f;
    if (flat && sig.ankle_speed[i] < settle_v * 2.0f) break;
    if (sig.ankle_speed[i] < settle_v) break;
    ++landing;
  }
  landing = std::max(landing, 1);
  int departing = 0;
  while (departing < best_len - landing - 1) {
    const int i = at(best_len - 1 - departing);
    if (sig.ankle_h[i] <= heel_h && sig.ankle_speed[i] < settle_v * 2.0f) break;
    ++departing;
  }
  departing = std::max(departing, 1);
  // Blends shorter than ~0.1 s pop: give Landing and Departing at least
  // that when the stance is long enough to keep a Supporting part.
  const int min_blend = std::max(1, static_cast<int>(std::lround(0.1f * fps)));
  if (best_len >= 3 * min_blend) {
    landing = std::max(landing, min_blend);
    departing = std::max(departing, min_blend);
  }
  if (landing + departing >= best_len) {
    landing = std::max(1, (best_len - 1) / 3);
    departing = std::max(1, (best_len - 1) / 3);
  }
  for (int k = 0; k < best_len; ++k) {
    FootPhase ph = FootPhase::kSupporting;
    if (k < landing) ph = FootPhase::kLanding;
    else if (k >= best_len - departing) ph = FootPhase::kDeparting;
    (*phases)[at(k)] = ph;
  }
  return Status::Ok();
}

// World positions of every joint of a closed cycle, frames 0..N (N wraps to
// frame 0 moved by the cycle's displacement).
std::vector<Vec3> cycle_world_positions(const Cycle& c) {
  const int n = c.frame_count, j = c.joint_count();
  std::vector<Vec3> out(static_cast<size_t>(n + 1) * j);
  std::vector<Transform> model(j);
  for (int f = 0; f <= n; ++f) {
    local_to_model_unchecked(c.skeleton.parents, c.frame(f % n), model);
    const Transform root = c.root[f].to_transform();
    for (int k = 0; k < j; ++k)
      out[static_cast<size_t>(f) * j + k] = transform_point(root, model[k].translation);
  }
  return out;
}

FootSignals foot_signals(const Cycle& c, const std::vector<Vec3>& world,
                         const FootPoints& fp) {
  const int n = c.frame_count, j = c.joint_count();
  FootSignals s;
  s.contact_h.resize(n);
  s.ankle_h.resize(n);
  s.tip_h.resize(n);
  s.speed.resize(n);
  s.ankle_speed.resize(n);
  auto pos = [&](int f, int joint) { return world[static_cast<size_t>(f) * j + joint]; };
  float base[kPointsPerFoot];
  for (int p = 0; p < fp.count; ++p) {
    base[p] = pos(0, fp.joint[p]).y;
    for (int f = 0; f < n; ++f) base[p] = std::min(base[p], pos(f, fp.joint[p]).y);
  }
  const float dt = 1.0f / c.fps;
  for (int f = 0; f < n; ++f) {
    float h[kPointsPerFoot] = {0.0f, 0.0f};
    int lowest = 0;
    for (int p = 0; p < fp.count; ++p) {
      h[p] = pos(f, fp.joint[p]).y - base[p];
      if (h[p] < h[lowest]) lowest = p;
    }
    s.ankle_h[f] = h[0];
    s.tip_h[f] = fp.count > 1 ? h[1] : h[0];
    s.contact_h[f] = h[lowest];
    auto hspeed = [&](int joint) {
      // Central difference; frame -1 is frame N-1 moved back by one cycle.
      const Vec3 next = pos(f + 1, joint);
      Vec3 prev;
      if (f > 0) {
        prev = pos(f - 1, joint);
      } else {
        const Vec3 d = pos(n, joint) - pos(0, joint);
        prev = pos(n - 1, joint) - d;
      }
      return glm::length(xz(next - prev)) / (2.0f * dt);
    };
    s.speed[f] = hspeed(fp.joint[lowest]);
    s.ankle_speed[f] = hspeed(fp.joint[0]);
  }
  return s;
}

// Moves the cycle's start to frame m (0 <= m < N).
void rotate_cycle(Cycle& c, int m) {
  const int n = c.frame_count, j = c.joint_count();
  if (m == 0) return;
  std::vector<Transform> locals(c.locals.size());
  std::vector<RootFrame> root(n + 1);
  const RootFrame d{c.root[n].x - c.root[0].x, c.root[n].z - c.root[0].z, 0.0f};
  for (int k = 0; k <= n; ++k) {
    const int src = k + m;
    RootFrame r = src <= n ? c.root[src] : c.root[src - n];
    if (src > n) r.x += d.x, r.z += d.z;
    root[k] = r;
    if (k < n)
      std::copy_n(c.locals.begin() + static_cast<size_t>(src % n) * j, j,
                  locals.begin() + static_cast<size_t>(k) * j);
  }
  const float x0 = root[0].x, z0 = root[0].z;
  for (RootFrame& r : root) r.x -= x0, r.z -= z0;
  c.locals = std::move(locals);
  c.root = std::move(root);
  for (auto& p : c.phases) std::rotate(p.begin(), p.begin() + m, p.end());
}

}  // namespace

Status set_phases(Cycle* cycle, const FootPoints feet[kSideCount], float leg,
                  const CycleAnalysisOptions& o, const std::string& who) {
  Cycle& c = *cycle;
  const int n = c.frame_count;
  // Phases per foot on the closed cycle.
  const std::vector<Vec3> world = cycle_world_positions(c);
  for (int side = 0; side < kSideCount; ++side) {
    const FootSignals sig = foot_signals(c, world, feet[side]);
    if (Status st = phases_for_foot(sig, leg, o, c.fps, &c.phases[side]); !st.ok())
      return Status{st.code(),
                    who + ": " + side_name(static_cast<Side>(side)) + " foot: " + st.message()};
  }
  // Start the cycle in the middle of the right foot's flight.
  {
    const auto& r = c.phases[static_cast<int>(Side::kRight)];
    int fly_start = -1, fly_len = 0;
    for (int i = 0; i < n; ++i) {
      if (r[i] != FootPhase::kFlying || r[(i + n - 1) % n] == FootPhase::kFlying) continue;
      int len = 0;
      while (len < n && r[(i + len) % n] == FootPhase::kFlying) ++len;
      if (len > fly_len) fly_len = len, fly_start = i;
    }
    if (fly_start < 0)
      return Status{StatusCode::kUnsupported, who + ": the right foot never flies"};
    rotate_cycle(c, (fly_start + fly_len / 2) % n);
  }
  return Status::Ok();
}

}  // namespace gait::cycle_steps
