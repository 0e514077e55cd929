#include "gait/offline/cycle_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "gait/core/fk.h"
#include "gait/offline/walk_check.h"

namespace gait {
namespace {

constexpr int kPointsPerFoot = 2;  // ankle and toe (or the foot's tip)

// Ground contact points of one foot.
struct FootPoints {
  int joint[kPointsPerFoot] = {kNoJoint, kNoJoint};
  int count = 0;
};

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

float leg_length(const Skeleton& s, const LegMap& legs) {
  std::vector<Transform> model(s.joint_count());
  local_to_model_unchecked(s.parents, s.rest, model);
  float sum = 0.0f;
  for (const LegJoints& l : legs.legs)
    sum += glm::length(model[l.lower].translation - model[l.upper].translation) +
           glm::length(model[l.foot].translation - model[l.lower].translation);
  return sum / kSideCount;
}

Vec2 xz(const Vec3& v) { return {v.x, v.z}; }

// Facing yaw from the hip joints: the character's left is +X when facing +Z.
float facing_yaw(const Vec3& left_hip, const Vec3& right_hip) {
  const Vec3 f = glm::cross(left_hip - right_hip, Vec3(0, 1, 0));
  return std::atan2(f.x, f.z);
}

float circular_mean(const std::vector<float>& angles, int first, int count) {
  double s = 0, c = 0;
  for (int i = first; i < first + count; ++i) {
    s += std::sin(angles[i]);
    c += std::cos(angles[i]);
  }
  return static_cast<float>(std::atan2(s, c));
}

// Marks the runs of `on` shorter than min_len as off, then fills off-gaps
// shorter than min_len, treating the signal as linear (not circular).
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

// Pose features per frame: joint positions in the frame of the hips'
// ground projection and facing, for seam matching.
struct Features {
  int joints = 0;
  std::vector<Vec3> q;  // frames * joints
  const Vec3* frame(int i) const { return q.data() + static_cast<size_t>(i) * joints; }
};

float pose_distance(const Features& f, int a, int b) {
  float d = 0.0f;
  const Vec3* pa = f.frame(a);
  const Vec3* pb = f.frame(b);
  for (int j = 0; j < f.joints; ++j) d = std::max(d, glm::length(pa[j] - pb[j]));
  return d;
}

float pose_distance_to_extrapolated(const Features& f, int last, int first) {
  float d = 0.0f;
  const Vec3* p1 = f.frame(last);
  const Vec3* p0 = f.frame(last - 1);
  const Vec3* pf = f.frame(first);
  for (int j = 0; j < f.joints; ++j)
    d = std::max(d, glm::length(2.0f * p1[j] - p0[j] - pf[j]));
  return d;
}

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

CycleReport summarize_cycle(const Cycle& c) {
  CycleReport r;
  r.frames = c.frame_count;
  r.fps = c.fps;
  r.duration_s = c.duration();
  r.stride_length_m = c.cycle_length();
  r.speed_mps = r.duration_s > 0 ? r.stride_length_m / r.duration_s : 0.0f;
  r.leg_length_m = leg_length(c.skeleton, c.legs);
  const int n = c.frame_count;
  int both = 0;
  for (int f = 0; f < n; ++f) {
    bool all = true;
    for (int s = 0; s < kSideCount; ++s)
      all = all && c.phases[s][f] != FootPhase::kFlying;
    both += all;
  }
  r.double_support_fraction = n ? static_cast<float>(both) / n : 0.0f;
  for (int s = 0; s < kSideCount; ++s) {
    FootReport& fr = r.feet[s];
    int stance = 0;
    for (int f = 0; f < n; ++f) stance += c.phases[s][f] != FootPhase::kFlying;
    fr.stance_fraction = n ? static_cast<float>(stance) / n : 0.0f;
    for (int f = 0; f < n;) {
      int e = f;
      while (e < n && c.phases[s][e] == c.phases[s][f]) ++e;
      fr.phases.push_back({c.phases[s][f], static_cast<float>(f) / n,
                           static_cast<float>(e) / n});
      f = e;
    }
  }
  return r;
}

Result<CycleAnalysis> analyze_cycle(const Character& ch, const LegMap& legs,
                                    const CycleAnalysisOptions& o) {
  const Skeleton& s = ch.skeleton;
  GAIT_RETURN_IF_ERROR(s.validate());
  GAIT_RETURN_IF_ERROR(ch.clip.validate());
  GAIT_RETURN_IF_ERROR(legs.validate(s));
  if (ch.clip.joint_count != s.joint_count())
    return Status{StatusCode::kInvalidArgument, "clip and skeleton joint counts differ"};
  if (!(o.target_fps > 0.0f) || !(o.contact_height > 0.0f) || !(o.contact_speed > 0.0f))
    return Status{StatusCode::kInvalidArgument,
                  "cycle analysis options must be positive"};
  const int j_count = s.joint_count();
  int first = o.first_frame < 0 ? 0 : o.first_frame;
  int last = o.last_frame < 0 ? ch.clip.frame_count - 1 : o.last_frame;
  if (first >= ch.clip.frame_count || last >= ch.clip.frame_count || last < first)
    return Status{StatusCode::kOutOfRange,
                  "frames " + std::to_string(first) + ".." + std::to_string(last) +
                      " are outside the clip's 0.." +
                      std::to_string(ch.clip.frame_count - 1)};
  const int f_count = last - first + 1;
  const float src_fps = ch.clip.fps;
  const float dt = 1.0f / src_fps;
  if (f_count < 8)
    return Status{StatusCode::kUnsupported,
                  "the clip has " + std::to_string(f_count) +
                      " frames; a walk cycle needs at least 8"};
  const float leg = leg_length(s, legs);
  if (!(leg > 0.05f))
    return Status{StatusCode::kUnsupported, "the legs have no length in the rest pose"};

  // 1. Model (= world) space of every source frame.
  std::vector<Transform> model(static_cast<size_t>(f_count) * j_count);
  for (int f = 0; f < f_count; ++f)
    local_to_model_unchecked(
        s.parents, ch.clip.frame(first + f),
        std::span(model.data() + static_cast<size_t>(f) * j_count, j_count));
  auto P = [&](int f, int joint) -> Vec3& {
    return model[static_cast<size_t>(f) * j_count + joint].translation;
  };
  FootPoints fps_[kSideCount] = {foot_points(s, legs.legs[0]), foot_points(s, legs.legs[1])};

  // 2. Heights above a (possibly tilted) floor: fit a line to the lowest
  // contact point per frame, refit on the points below the first fit.
  std::vector<float> low(f_count);
  float base_point[kSideCount][kPointsPerFoot];
  for (int side = 0; side < kSideCount; ++side)
    for (int p = 0; p < fps_[side].count; ++p) {
      float m = P(0, fps_[side].joint[p]).y;
      for (int f = 0; f < f_count; ++f) m = std::min(m, P(f, fps_[side].joint[p]).y);
      base_point[side][p] = m;
    }
  for (int f = 0; f < f_count; ++f) {
    float m = 1e9f;
    for (int side = 0; side < kSideCount; ++side)
      for (int p = 0; p < fps_[side].count; ++p)
        m = std::min(m, P(f, fps_[side].joint[p]).y - base_point[side][p]);
    low[f] = m;
  }
  double fit_a = 0, fit_b = 0;
  for (int iter = 0; iter < 2; ++iter) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, cnt = 0;
    for (int f = 0; f < f_count; ++f) {
      if (iter > 0 && low[f] > fit_a + fit_b * f) continue;
      sx += f, sy += low[f], sxx += double(f) * f, sxy += double(f) * low[f], ++cnt;
    }
    const double den = cnt * sxx - sx * sx;
    if (cnt < 2 || std::abs(den) < 1e-9) break;
    fit_b = (cnt * sxy - sx * sy) / den;
    fit_a = (sy - fit_b * sx) / cnt;
  }
  auto height = [&](int f, int side, int p) {
    return P(f, fps_[side].joint[p]).y - base_point[side][p] -
           static_cast<float>(fit_a + fit_b * f);
  };

  // 3. Root motion: derive it from the stance feet when the clip walks in place.
  const Vec3 hips0 = P(0, legs.hips), hips1 = P(f_count - 1, legs.hips);
  const float travel_speed = glm::length(xz(hips1 - hips0)) / ((f_count - 1) * dt);
  bool derived = false;
  if (travel_speed < 0.1f * leg) {
    derived = true;
    const float sigma = 0.012f * leg;
    // Only a point moving backward (against the body's facing) can be the
    // one on the ground: when both feet are in the air, the lowest point
    // may be a foot swinging forward, and following it would walk the root
    // backward (CesiumMan: 14 cm back per step). A point counts fully once
    // it moves backward by 1 % of the leg per frame; with none moving
    // backward, the root keeps the last frame's motion.
    const float back_full = 0.01f * leg;
    Vec2 offset(0.0f), last_step(0.0f);
    std::vector<Vec2> offsets(f_count, Vec2(0.0f));
    for (int f = 0; f + 1 < f_count; ++f) {
      const float yaw_f = facing_yaw(P(f, legs.legs[0].upper), P(f, legs.legs[1].upper));
      const Vec2 forward(std::sin(yaw_f), std::cos(yaw_f));
      Vec2 num(0.0f);
      float den = 0.0f;
      float hmin = 1e9f;
      for (int side = 0; side < kSideCount; ++side)
        for (int p = 0; p < fps_[side].count; ++p)
          hmin = std::min(hmin, 0.5f * (height(f, side, p) + height(f + 1, side, p)));
      for (int side = 0; side < kSideCount; ++side)
        for (int p = 0; p < fps_[side].count; ++p) {
          const float h = 0.5f * (height(f, side, p) + height(f + 1, side, p));
          const int joint = fps_[side].joint[p];
          const Vec2 d = xz(P(f + 1, joint) - P(f, joint));
          const float back = std::clamp(-glm::dot(d, forward) / back_full, 0.0f, 1.0f);
          const float w = std::exp(-(h - hmin) / sigma) * back;
          num += w * d;
          den += w;
        }
      const Vec2 step = den > 1e-6f ? -num / den : last_step;
      offset += step;
      last_step = step;
      offsets[f + 1] = offset;
    }
    for (int f = 0; f < f_count; ++f)
      for (int k = 0; k < j_count; ++k) {
        P(f, k).x += offsets[f].x;
        P(f, k).z += offsets[f].y;
      }
  }

  // 4. Facing, features and contacts of the source frames.
  std::vector<float> yaw(f_count);
  for (int f = 0; f < f_count; ++f)
    yaw[f] = facing_yaw(P(f, legs.legs[0].upper), P(f, legs.legs[1].upper));
  Features feat;
  feat.joints = j_count;
  feat.q.resize(model.size());
  for (int f = 0; f < f_count; ++f) {
    const Vec3 h = P(f, legs.hips);
    const Quat inv = yaw_rotation(-yaw[f]);
    for (int k = 0; k < j_count; ++k) {
      const Vec3 d = P(f, k) - Vec3(h.x, 0.0f, h.z);
      feat.q[static_cast<size_t>(f) * j_count + k] = inv * d;
    }
  }
  // Contact onsets per foot from height and speed, for the period estimate.
  std::vector<int> onsets[kSideCount];
  for (int side = 0; side < kSideCount; ++side) {
    std::vector<float> hc(f_count), v(f_count);
    for (int f = 0; f < f_count; ++f) {
      int lowest = 0;
      for (int p = 1; p < fps_[side].count; ++p)
        if (height(f, side, p) < height(f, side, lowest)) lowest = p;
      hc[f] = height(f, side, lowest);
      const int a = std::max(0, f - 1), b = std::min(f_count - 1, f + 1);
      const int joint = fps_[side].joint[lowest];
      v[f] = b > a ? glm::length(xz(P(b, joint) - P(a, joint))) / ((b - a) * dt) : 0.0f;
    }
    std::vector<float> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const float vmax = sorted[static_cast<size_t>(0.95 * (f_count - 1))];
    std::vector<bool> c(f_count);
    for (int f = 0; f < f_count; ++f)
      c[f] = hc[f] < o.contact_height * leg && v[f] < o.contact_speed * vmax;
    clean_runs(c, std::max(2, static_cast<int>(std::lround(0.06f * src_fps))), false);
    for (int f = 1; f < f_count; ++f)
      if (c[f] && !c[f - 1]) onsets[side].push_back(f);
  }
  std::vector<int> periods;
  for (const auto& on : onsets)
    for (size_t i = 1; i < on.size(); ++i) periods.push_back(on[i] - on[i - 1]);
  int period_estimate = 0;
  if (!periods.empty()) {
    std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
    period_estimate = periods[periods.size() / 2];
  } else if (!onsets[0].empty() && !onsets[1].empty()) {
    period_estimate = 2 * std::abs(onsets[0][0] - onsets[1][0]);
  }

  // 5. Choose the cycle: a window [a, a+P] whose ends match (P frames), or the
  // whole clip as a loop (with or without a duplicated last frame).
  enum class Mode { kWindow, kWrap } mode = Mode::kWrap;
  int best_a = 0, best_p = f_count;
  float best_seam = 1e9f, best_score = 1e9f;
  const bool multi_cycle = period_estimate > 0 && period_estimate < 0.8f * f_count;
  if (multi_cycle) {
    const int pmin = std::max(8, static_cast<int>(0.8f * period_estimate));
    const int pmax = std::min(f_count - 2, static_cast<int>(1.2f * period_estimate));
    for (int p = pmin; p <= pmax; ++p)
      for (int a = 0; a + p + 1 < f_count; ++a) {
        const float d0 = pose_distance(feat, a, a + p);
        const float score = d0 + pose_distance(feat, a + 1, a + p + 1);
        if (score < best_score) {
          best_score = score, best_seam = d0, best_a = a, best_p = p;
          mode = Mode::kWindow;
        }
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
  const int pw = best_p;  // cycle length in source frames

  // 6. Root trajectory and root-relative locals for window frames 0..pw.
  const float root_yaw = circular_mean(yaw, best_a, std::min(pw, f_count - best_a));
  std::vector<RootFrame> root(pw + 1);
  std::vector<Transform> rel(static_cast<size_t>(pw + 1) * j_count);
  for (int k = 0; k <= pw; ++k) {
    const bool synth = mode == Mode::kWrap && k == pw;
    const int f = synth ? 0 : best_a + k;
    if (!synth) {
      const Vec3 h = P(f, legs.hips);
      root[k] = {h.x, h.z, root_yaw};
    } else {
      // The loop's frame N: extrapolate the root by one frame step.
      const RootFrame& a = root[pw - 1];
      const RootFrame& b = root[pw - 2];
      root[k] = {2 * a.x - b.x, 2 * a.z - b.z, root_yaw};
    }
    // The synthetic frame N is frame 0's pose: relative to frame 0's root
    // (its own root is frame 0's moved by one stride, as is the pose).
    const Transform inv_root = inverse((synth ? root[0] : root[k]).to_transform());
    const auto src = ch.clip.frame(first + f);
    for (int joint = 0; joint < j_count; ++joint) {
      Transform t = src[joint];
      if (s.parents[joint] == kNoJoint) {
        if (derived) {
          // Root motion derived above is a world offset on each root joint.
          const Vec3& moved = P(f, joint);
          t.translation = moved;
        }
        t = inv_root * t;
      }
      rel[static_cast<size_t>(k) * j_count + joint] = t;
    }
  }
  // Close the loop: spread the residual between frame pw and frame 0.
  for (int joint = 0; joint < j_count; ++joint) {
    const Transform& t0 = rel[joint];
    const Transform& tn = rel[static_cast<size_t>(pw) * j_count + joint];
    const Quat dq = t0.rotation * glm::inverse(tn.rotation);
    const Vec3 dtv = t0.translation - tn.translation;
    const Vec3 dsc = t0.scale - tn.scale;
    for (int k = 1; k <= pw; ++k) {
      const float w = static_cast<float>(k) / pw;
      Transform& t = rel[static_cast<size_t>(k) * j_count + joint];
      t.rotation = glm::normalize(nlerp(Quat(1, 0, 0, 0), dq, w) * t.rotation);
      t.translation += dtv * w;
      t.scale += dsc * w;
    }
  }
  // Canonical frame: start at the origin, walk along +Z.
  {
    const float dx = root[pw].x - root[0].x, dz = root[pw].z - root[0].z;
    const float alpha = std::atan2(dx, dz);
    const float x0 = root[0].x, z0 = root[0].z;
    for (RootFrame& r : root) {
      const Vec2 v = rotate_xz(Vec2(r.x - x0, r.z - z0), -alpha);
      r = {v.x, v.y, wrap_angle(r.yaw - alpha)};
    }
  }

  // 7. Resample to about target_fps.
  const float duration = pw / src_fps;
  const int n = std::max(8, static_cast<int>(std::lround(duration * o.target_fps)));
  CycleAnalysis out;
  Cycle& c = out.cycle;
  c.skeleton = s;
  c.legs = legs;
  c.frame_count = n;
  c.fps = n / duration;
  c.locals.resize(static_cast<size_t>(n) * j_count);
  c.root.resize(n + 1);
  for (int k = 0; k <= n; ++k) {
    const float u = static_cast<float>(k) * pw / n;
    const int i0 = std::min(static_cast<int>(u), pw - 1);
    const float t = u - i0;
    c.root[k] = {root[i0].x + (root[i0 + 1].x - root[i0].x) * t,
                 root[i0].z + (root[i0 + 1].z - root[i0].z) * t, root[i0].yaw};
    if (k == n) break;
    for (int joint = 0; joint < j_count; ++joint)
      c.locals[static_cast<size_t>(k) * j_count + joint] =
          lerp(rel[static_cast<size_t>(i0) * j_count + joint],
               rel[static_cast<size_t>(i0 + 1) * j_count + joint], t);
  }
  c.root[n] = root[pw];

  // 8. Phases per foot on the closed cycle.
  const std::vector<Vec3> world = cycle_world_positions(c);
  for (int side = 0; side < kSideCount; ++side) {
    const FootSignals sig = foot_signals(c, world, fps_[side]);
    if (Status st = phases_for_foot(sig, leg, o, c.fps, &c.phases[side]); !st.ok())
      return Status{st.code(), ch.name + ": " + side_name(static_cast<Side>(side)) +
                                   " foot: " + st.message()};
  }
  // 9. Start the cycle in the middle of the right foot's flight.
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
      return Status{StatusCode::kUnsupported, ch.name + ": the right foot never flies"};
    rotate_cycle(c, (fly_start + fly_len / 2) % n);
  }
  GAIT_RETURN_IF_ERROR(c.validate());

  out.report = summarize_cycle(c);
  out.report.seam_error = best_seam;
  out.report.source_first = first + best_a;
  out.report.source_last = first + best_a + pw - (mode == Mode::kWrap ? 1 : 0);
  out.report.root_motion_derived = derived;
  GAIT_RETURN_IF_ERROR(check_walk(out.report, ch.name, ch.clip.fps));
  return out;
}

std::string format_cycle_report(const CycleAnalysis& a) {
  const CycleReport& r = a.report;
  std::ostringstream o;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "cycle: %d frames at %.2f fps = %.3f s, stride %.3f m, speed %.3f m/s\n"
                "source frames %d..%d, seam error %.4f m, root motion %s, leg %.3f m\n"
                "double support %.1f %%\n",
                r.frames, r.fps, r.duration_s, r.stride_length_m, r.speed_mps,
                r.source_first, r.source_last, r.seam_error,
                r.root_motion_derived ? "derived from the stance feet" : "from the hips",
                r.leg_length_m, 100.0f * r.double_support_fraction);
  o << buf;
  static const char kLetter[] = {'F', 'L', 'S', 'D'};
  for (int side : {static_cast<int>(Side::kRight), static_cast<int>(Side::kLeft)}) {
    std::snprintf(buf, sizeof buf, "%-5s stance %.1f %%  ", side_name(static_cast<Side>(side)),
                  100.0f * r.feet[side].stance_fraction);
    o << buf;
    for (FootPhase p : a.cycle.phases[side]) o << kLetter[static_cast<int>(p)];
    o << "\n";
  }
  o << "(F Flying, L Landing, S Supporting, D Departing; one letter per frame)\n";
  o << "phase        right             left\n";
  for (int side : {static_cast<int>(Side::kRight), static_cast<int>(Side::kLeft)}) {
    o << side_name(static_cast<Side>(side)) << ":";
    for (const PhaseInterval& p : r.feet[side].phases) {
      std::snprintf(buf, sizeof buf, " %s [%.3f, %.3f)", foot_phase_name(p.phase), p.start, p.end);
      o << buf;
    }
    o << "\n";
  }
  return o.str();
}

std::string cycle_report_json(const CycleReport& r, int indent) {
  nlohmann::ordered_json j;
  j["frames"] = r.frames;
  j["fps"] = r.fps;
  j["duration_s"] = r.duration_s;
  j["stride_length_m"] = r.stride_length_m;
  j["speed_mps"] = r.speed_mps;
  j["seam_error"] = r.seam_error;
  j["seam_error_unit"] = "m";
  j["source_frames"] = {r.source_first, r.source_last};
  j["root_motion_derived"] = r.root_motion_derived;
  j["double_support_fraction"] = r.double_support_fraction;
  j["leg_length_m"] = r.leg_length_m;
  for (int side = 0; side < kSideCount; ++side) {
    nlohmann::ordered_json f;
    f["stance_fraction"] = r.feet[side].stance_fraction;
    f["phases"] = nlohmann::json::array();
    for (const PhaseInterval& p : r.feet[side].phases)
      f["phases"].push_back({{"phase", foot_phase_name(p.phase)}, {"start", p.start}, {"end", p.end}});
    j["feet"][side_name(static_cast<Side>(side))] = f;
  }
  return j.dump(indent);
}

}  // namespace gait
