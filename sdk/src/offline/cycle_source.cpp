// The source take of cycle analysis (cycle_steps.h): the searched frames in
// world space above a fitted floor, root motion derived from the stance
// feet when the clip walks in place, the facing and pose features of every
// frame, and the foot contacts that estimate the step period.
#include <algorithm>
#include <cmath>
#include <vector>

#include "cycle_steps.h"
#include "gait/core/fk.h"

namespace gait::cycle_steps {
namespace {

// Facing yaw from the hip joints: the character's left is +X when facing +Z.
float facing_yaw(const Vec3& left_hip, const Vec3& right_hip) {
  const Vec3 f = glm::cross(left_hip - right_hip, Vec3(0, 1, 0));
  return std::atan2(f.x, f.z);
}

// 1. Model (= world) space of every source frame.
void world_poses(const Character& ch, SourceTake* t) {
  const Skeleton& s = *t->skeleton;
  const int f_count = t->frames, j_count = t->joints, first = t->first;
  t->model.resize(static_cast<size_t>(f_count) * j_count);
  std::vector<Transform>& model = t->model;
  for (int f = 0; f < f_count; ++f)
    local_to_model_unchecked(
        s.parents, ch.clip.frame(first + f),
        std::span(model.data() + static_cast<size_t>(f) * j_count, j_count));
}

// 2. Heights above a (possibly tilted) floor: fit a line to the lowest
// contact point per frame, refit on the points below the first fit.
void fit_floor(SourceTake* t) {
  const int f_count = t->frames;
  const FootPoints* feet = t->feet;
  auto P = [t](int f, int joint) -> const Vec3& { return t->pos(f, joint); };
  auto& base_point = t->base_point;
  std::vector<float> low(f_count);
  for (int side = 0; side < kSideCount; ++side)
    for (int p = 0; p < feet[side].count; ++p) {
      float m = P(0, feet[side].joint[p]).y;
      for (int f = 0; f < f_count; ++f) m = std::min(m, P(f, feet[side].joint[p]).y);
      base_point[side][p] = m;
    }
  for (int f = 0; f < f_count; ++f) {
    float m = 1e9f;
    for (int side = 0; side < kSideCount; ++side)
      for (int p = 0; p < feet[side].count; ++p)
        m = std::min(m, P(f, feet[side].joint[p]).y - base_point[side][p]);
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
  t->floor_a = fit_a;
  t->floor_b = fit_b;
}

// 3. Root motion: derive it from the stance feet when the clip walks in place.
void derive_root_motion(SourceTake* t) {
  const int f_count = t->frames, j_count = t->joints;
  const float dt = t->dt, leg = t->leg;
  const LegMap& legs = *t->legs;
  const FootPoints* feet = t->feet;
  auto P = [t](int f, int joint) -> Vec3& { return t->pos(f, joint); };
  auto height = [t](int f, int side, int p) { return t->height(f, side, p); };
  const Vec3 hips0 = P(0, legs.hips), hips1 = P(f_count - 1, legs.hips);
  const float travel_speed = glm::length(xz(hips1 - hips0)) / ((f_count - 1) * dt);
  if (travel_speed < 0.1f * leg) {
    t->root_motion_derived = true;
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
        for (int p = 0; p < feet[side].count; ++p)
          hmin = std::min(hmin, 0.5f * (height(f, side, p) + height(f + 1, side, p)));
      for (int side = 0; side < kSideCount; ++side)
        for (int p = 0; p < feet[side].count; ++p) {
          const float h = 0.5f * (height(f, side, p) + height(f + 1, side, p));
          const int joint = feet[side].joint[p];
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
}

// 4. Facing and features of the source frames.
void facing_and_features(SourceTake* t) {
  const int f_count = t->frames, j_count = t->joints;
  const LegMap& legs = *t->legs;
  auto P = [t](int f, int joint) -> const Vec3& { return t->pos(f, joint); };
  std::vector<float>& yaw = t->yaw;
  yaw.resize(f_count);
  for (int f = 0; f < f_count; ++f)
    yaw[f] = facing_yaw(P(f, legs.legs[0].upper), P(f, legs.legs[1].upper));
  Features& feat = t->features;
  feat.joints = j_count;
  feat.q.resize(t->model.size());
  for (int f = 0; f < f_count; ++f) {
    const Vec3 h = P(f, legs.hips);
    const Quat inv = yaw_rotation(-yaw[f]);
    for (int k = 0; k < j_count; ++k) {
      const Vec3 d = P(f, k) - Vec3(h.x, 0.0f, h.z);
      feat.q[static_cast<size_t>(f) * j_count + k] = inv * d;
    }
  }
}

// Contact onsets per foot from height and speed, for the period estimate.
void contacts_and_period(SourceTake* t, const CycleAnalysisOptions& o) {
  const int f_count = t->frames;
  const float dt = t->dt, leg = t->leg, src_fps = t->fps;
  const FootPoints* feet = t->feet;
  auto P = [t](int f, int joint) -> const Vec3& { return t->pos(f, joint); };
  auto height = [t](int f, int side, int p) { return t->height(f, side, p); };
  std::vector<int> onsets[kSideCount];
  std::vector<bool> contact_src[kSideCount];
  for (int side = 0; side < kSideCount; ++side) {
    std::vector<float> hc(f_count), v(f_count);
    for (int f = 0; f < f_count; ++f) {
      int lowest = 0;
      for (int p = 1; p < feet[side].count; ++p)
        if (height(f, side, p) < height(f, side, lowest)) lowest = p;
      hc[f] = height(f, side, lowest);
      const int a = std::max(0, f - 1), b = std::min(f_count - 1, f + 1);
      const int joint = feet[side].joint[lowest];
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
    t->contact[side] = std::move(c);
  }
  std::vector<int> periods;
  for (const auto& on : onsets)
    for (size_t i = 1; i < on.size(); ++i) periods.push_back(on[i] - on[i - 1]);
  int& period_estimate = t->period_estimate;
  if (!periods.empty()) {
    std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
    period_estimate = periods[periods.size() / 2];
  } else if (!onsets[0].empty() && !onsets[1].empty()) {
    period_estimate = 2 * std::abs(onsets[0][0] - onsets[1][0]);
  }
}

}  // namespace

SourceTake read_source_take(const Character& ch, const LegMap& legs, int first, int frames,
                            float leg, const CycleAnalysisOptions& o) {
  SourceTake t;
  t.skeleton = &ch.skeleton;
  t.legs = &legs;
  t.first = first;
  t.frames = frames;
  t.joints = ch.skeleton.joint_count();
  t.fps = ch.clip.fps;
  t.dt = 1.0f / t.fps;
  t.leg = leg;
  t.feet[0] = foot_points(ch.skeleton, legs.legs[0]);
  t.feet[1] = foot_points(ch.skeleton, legs.legs[1]);
  world_poses(ch, &t);
  fit_floor(&t);
  derive_root_motion(&t);
  facing_and_features(&t);
  contacts_and_period(&t, o);
  return t;
}

}  // namespace gait::cycle_steps
