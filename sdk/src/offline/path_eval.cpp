#include "gait/offline/path_eval.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <nlohmann/json.hpp>

#include "gait/offline/motion_meter.h"
#include "gait/runtime/capsule.h"

namespace gait {
namespace {

float path_length(std::span<const Vec2> pts) {
  float l = 0.0f;
  for (size_t i = 1; i < pts.size(); ++i) l += glm::length(pts[i] - pts[i - 1]);
  return l;
}

float quat_angle(const Quat& a, const Quat& b) {
  const float d = std::min(1.0f, std::abs(glm::dot(a, b)));
  return 2.0f * std::acos(d);
}

bool finite_transform(const Transform& t) {
  return is_finite(t.translation) && std::isfinite(t.rotation.w) && std::isfinite(t.rotation.x) &&
         std::isfinite(t.rotation.y) && std::isfinite(t.rotation.z);
}

// The exact distance from a point to a polyline, as distance_to_polyline()
// gives it, in about O(log n) per query instead of O(n): a binary tree over
// runs of consecutive segments (consecutive segments of a path lie near
// each other), each node with the bounding box of its run, searched nearest
// box first and pruned by box distance. Written here because the measure
// needs segment distances (not point neighbours, which FLANN gives).
class PolylineDistance {
 public:
  explicit PolylineDistance(std::span<const Vec2> pts) : pts_(pts.begin(), pts.end()) {
    if (pts_.size() >= 2) build(0, static_cast<int>(pts_.size()) - 1);
  }

  float operator()(Vec2 p) const {
    if (pts_.size() < 2) return distance_to_polyline(pts_, p);
    float best = std::numeric_limits<float>::infinity();
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (n.left < 0) {
        for (int i = n.first; i < n.last; ++i)
          best = std::min(best, distance_to_polyline(std::span(pts_).subspan(i, 2), p));
        continue;
      }
      const Node& a = nodes_[n.left];
      const Node& b = nodes_[n.right];
      const float da = box_distance(a, p), db = box_distance(b, p);
      // Nearer child last, so it is searched first. The margin keeps a
      // segment whose computed distance rounds below its box's bound.
      const int near = da <= db ? n.left : n.right, far = da <= db ? n.right : n.left;
      const float d_near = std::min(da, db), d_far = std::max(da, db);
      if (d_far - margin(nodes_[far], p) < best) stack[top++] = far;
      if (d_near - margin(nodes_[near], p) < best) stack[top++] = near;
    }
    return best;
  }

 private:
  struct Node {
    Vec2 lo, hi;
    int first, last;  // segments [first, last)
    int left = -1, right = -1;
  };
  static constexpr int kLeaf = 8;  // segments per leaf

  int build(int first, int last) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back({pts_[first], pts_[first], first, last});
    Vec2 lo = pts_[first], hi = pts_[first];
    for (int i = first + 1; i <= last; ++i) {
      lo = glm::min(lo, pts_[i]);
      hi = glm::max(hi, pts_[i]);
    }
    nodes_[id].lo = lo;
    nodes_[id].hi = hi;
    if (last - first > kLeaf) {
      const int mid = first + (last - first) / 2;
      const int l = build(first, mid);
      const int r = build(mid, last);
      nodes_[id].left = l;
      nodes_[id].right = r;
    }
    return id;
  }
  static float box_distance(const Node& n, Vec2 p) {
    const Vec2 d = glm::max(glm::max(n.lo - p, p - n.hi), Vec2(0.0f));
    return glm::length(d);
  }
  static float margin(const Node& n, Vec2 p) {
    const float m = std::max({std::abs(p.x), std::abs(p.y), std::abs(n.lo.x), std::abs(n.lo.y),
                              std::abs(n.hi.x), std::abs(n.hi.y)});
    return 1e-6f * (1.0f + m);
  }

  std::vector<Vec2> pts_;
  std::vector<Node> nodes_;
};

}  // namespace

float default_follow_time(float path_length_m, float speed_mps) {
  const double t = 3.0 * path_length_m / std::max(speed_mps, kMinPathSpeed) + 8.0;
  return static_cast<float>(std::min(t, static_cast<double>(kMaxFollowTime)));
}

Result<FollowResult> simulate_follow(std::shared_ptr<const ParamIndex> index, const PathSpec& spec,
                                     const FollowOptions& o) {
  if (!index) return Status{StatusCode::kInvalidArgument, "follow: the ParamIndex is null"};
  if (!(o.dt >= 1e-4f && o.dt <= 1.0f))
    return Status{StatusCode::kInvalidArgument, "follow: dt must be 0.0001..1 s"};
  if (!(o.hold_after_arrival >= 0.0f && o.hold_after_arrival <= 60.0f))
    return Status{StatusCode::kInvalidArgument, "follow: hold_after_arrival must be 0..60 s"};
  if (!(o.max_time >= 0.0f && o.max_time <= kMaxFollowTime))
    return Status{StatusCode::kInvalidArgument,
                  "follow: max_time must be 0 (from the path) or at most " +
                      std::to_string(static_cast<int>(kMaxFollowTime)) + " s"};
  // A speed below the stand speed never moves the character: the walk would
  // only end at max_time.
  auto too_slow = [&](float v) { return !(v >= o.controller.stand_speed) || !std::isfinite(v); };
  if (too_slow(spec.speed))
    return Status{StatusCode::kInvalidArgument,
                  spec.name + ": speed " + std::to_string(spec.speed) +
                      " m/s is below the controller's stand speed " +
                      std::to_string(o.controller.stand_speed) +
                      " m/s: the character would stand still"};
  for (const auto& [at, v] : spec.speed_changes)
    if (too_slow(v))
      return Status{StatusCode::kInvalidArgument,
                    spec.name + ": a speed change to " + std::to_string(v) +
                        " m/s is below the controller's stand speed " +
                        std::to_string(o.controller.stand_speed) + " m/s"};
  Result<std::unique_ptr<Controller>> made = Controller::create(index, o.controller);
  if (!made.ok()) return made.status();
  Controller& ctl = **made;
  const MotionAsset& asset = index->asset();
  const Cycle& cyc = asset.cycle();
  PathFollowerSettings fs = o.follower;
  fs.speed = spec.speed;
  fs.facing = spec.facing;
  PathFollower follower(fs);
  if (spec.facing) GAIT_RETURN_IF_ERROR(ctl.teleport(Vec2(0.0f), *spec.facing));
  GAIT_RETURN_IF_ERROR(follower.set_path(Vec2(0.0f), spec.waypoints));
  std::vector<Vec2> reference(follower.points().begin(), follower.points().end());

  FollowResult result;
  FollowMeasures& m = result.measures;
  m.path_length_m = path_length(reference);
  m.expected_time_s = m.path_length_m / spec.speed;
  const double max_time =
      o.max_time > 0.0f ? o.max_time : default_follow_time(m.path_length_m, spec.speed);
  // Time is counted in ticks (a float clock stops advancing at 2^19 s of
  // 1/60 s ticks and runs short well before).
  // (A thousandth of a tick of slack: 1/60 s is not exact in float.)
  const auto max_ticks = static_cast<int64_t>(std::ceil(max_time / o.dt - 1e-3));
  const auto record_ticks = static_cast<int64_t>(std::floor(o.record_max_time / o.dt + 1e-3));
  PolylineDistance path_distance(reference);

  // The whole-body and contact measures; its reference heights of the
  // contact points (their lowest in the cycle) serve the skate below too.
  MotionMeter meter(asset, o.dt);
  int tip[kSideCount];
  float base_ankle[kSideCount], base_tip[kSideCount];
  for (int s = 0; s < kSideCount; ++s) {
    tip[s] = meter.tip(static_cast<Side>(s));
    base_ankle[s] = meter.base_ankle(static_cast<Side>(s));
    base_tip[s] = meter.base_tip(static_cast<Side>(s));
  }
  // The source's own largest per-tick change of joint angular velocity.
  const int joints = cyc.joint_count();
  float source_pop = 1e-6f;
  {
    std::vector<Transform> prev(joints), cur(joints);
    std::vector<float> w_prev(joints, 0.0f);
    const float du = o.dt * cyc.fps;
    bool have_w = false;
    for (int t = 0; t * du < 2.0f * cyc.frame_count; ++t) {
      const float u = std::fmod(t * du, static_cast<float>(cyc.frame_count));
      const int i0 = std::min(static_cast<int>(u), cyc.frame_count - 1);
      const auto a = cyc.frame(i0), b = cyc.frame((i0 + 1) % cyc.frame_count);
      for (int j = 0; j < joints; ++j) cur[j] = lerp(a[j], b[j], u - i0);
      if (t > 0) {
        for (int j = 0; j < joints; ++j) {
          const float w = quat_angle(prev[j].rotation, cur[j].rotation) / o.dt;
          if (have_w) source_pop = std::max(source_pop, std::abs(w - w_prev[j]));
          w_prev[j] = w;
        }
        have_w = true;
      }
      prev = cur;
    }
  }

  std::vector<Transform> prev_local(joints);
  std::vector<float> w_prev(joints, 0.0f);
  Vec3 prev_pts[kSideCount][2];
  Vec3 support_start[kSideCount];
  FootPhase prev_phase[kSideCount] = {FootPhase::kFlying, FootPhase::kFlying};
  double skate = 0.0, path_err_sum = 0.0, quality_sum = 0.0, facing_err_sum = 0.0;
  int facing_ticks = 0;
  double skate_phase[kFootPhaseCount] = {0.0, 0.0, 0.0, 0.0};  // by the foot's phase
  int ik_fail = 0;
  size_t next_speed = 0, next_retarget = 0;
  float pop = 0.0f;
  int64_t ran = 0;  // ticks run
  float last_heading = 0.0f;  // the facing the last tick asked for
  // Responsiveness bookkeeping.
  float heading_event = -1.0f, speed_event = -1.0f, speed_from = 0.0f, speed_to = 0.0f;
  for (int64_t tick = 0; tick < max_ticks; ++tick) {
    const auto t = static_cast<float>(static_cast<double>(tick) * o.dt);  // s, at the tick's start
    ran = tick + 1;
    // Speed schedule by arc length travelled (from the follower's remaining).
    const float travelled = m.path_length_m - glm::length(reference.back() - ctl.position());
    while (next_speed < spec.speed_changes.size() &&
           spec.speed_changes[next_speed].first <= std::max(0.0f, travelled)) {
      PathFollowerSettings s2 = follower.settings();
      s2.speed = spec.speed_changes[next_speed].second;
      follower.set_settings(s2);
      if (speed_event < 0.0f && tick > 0) {
        speed_event = t;
        speed_from = ctl.speed();
        speed_to = s2.speed;
      }
      ++next_speed;
    }
    while (next_retarget < spec.retargets.size() && spec.retargets[next_retarget].first <= t) {
      GAIT_RETURN_IF_ERROR(follower.set_target(ctl.position(), spec.retargets[next_retarget].second));
      reference.assign(follower.points().begin(), follower.points().end());
      path_distance = PolylineDistance(reference);
      ++next_retarget;
    }
    FollowCommand cmd;
    GAIT_RETURN_IF_ERROR(follower.step(ctl, o.dt, &cmd));
    last_heading = cmd.heading;
    ++m.ticks;
    const Transform root = ctl.root_transform();
    const auto local = ctl.local_pose();
    const auto model = ctl.model_pose();
    bool bad = !finite_transform(root);
    for (int j = 0; j < joints && !bad; ++j) bad = !finite_transform(local[j]) || !finite_transform(model[j]);
    if (bad) {
      ++m.nan_count;
      continue;
    }
    quality_sum += ctl.quality();
    meter.add_tick(ctl);
    // Feet: skate, drift, ground, IK.
    for (int s = 0; s < kSideCount; ++s) {
      const LegJoints& l = cyc.legs.legs[s];
      const Vec3 pts[2] = {transform_point(root, model[l.foot].translation),
                           transform_point(root, model[tip[s]].translation)};
      const float base[2] = {base_ankle[s], base_tip[s]};
      const FootState& f = ctl.foot(static_cast<Side>(s));
      for (int p = 0; p < 2; ++p) {
        const float h = pts[p].y - base[p];
        m.ground_penetration_m = std::max(m.ground_penetration_m, -h);
        if (tick > 0 && h < kSkateHeight) {
          const Vec3 d = pts[p] - prev_pts[s][p];
          const float v = std::hypot(d.x, d.z) / o.dt;
          const float sk = v * skate_weight(h) * o.dt;
          skate += sk;
          skate_phase[static_cast<int>(f.phase)] += sk;
        }
        prev_pts[s][p] = pts[p];
      }
      if (f.phase == FootPhase::kSupporting) {
        if (prev_phase[s] != FootPhase::kSupporting) support_start[s] = pts[0];
        m.planted_drift_mm = std::max(m.planted_drift_mm, 1000.0f * glm::length(pts[0] - support_start[s]));
      }
      prev_phase[s] = f.phase;
      if (f.ik_residual > 0.001f) ++ik_fail;
      m.ik_max_residual_m = std::max(m.ik_max_residual_m, f.ik_residual);
    }
    // Leg collision on the output pose.
    {
      Capsule caps[kSideCount][3];
      for (int s = 0; s < kSideCount; ++s) {
        const LegJoints& l = cyc.legs.legs[s];
        float radii[3];
        asset.leg(static_cast<Side>(s)).radii(radii);
        leg_capsules(model[l.upper].translation, model[l.lower].translation,
                     model[l.foot].translation,
                     model[tip[s]].translation, radii, caps[s]);
      }
      float sep = 1e9f;
      for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y) sep = std::min(sep, capsule_separation(caps[0][x], caps[1][y]));
      if (sep < 0.0f) ++m.leg_collision_ticks;
    }
    // Pops: per-tick change of each joint's angular velocity.
    if (tick > 0) {
      for (int j = 0; j < joints; ++j) {
        const float w = quat_angle(prev_local[j].rotation, local[j].rotation) / o.dt;
        if (tick > 1) pop = std::max(pop, std::abs(w - w_prev[j]));
        w_prev[j] = w;
      }
    }
    std::copy(local.begin(), local.end(), prev_local.begin());
    // Path error and responsiveness.
    const float err = path_distance(ctl.position());
    path_err_sum += err;
    m.path_error_max_m = std::max(m.path_error_max_m, err);
    const float facing = yaw_of(root.rotation);
    const float heading_err = std::abs(wrap_angle(cmd.heading - facing));
    if (!cmd.arrived) {
      // The chest against the facing the walk is asked for: the path's
      // fixed facing, or the way the follower steers.
      const float chest_err = std::abs(wrap_angle(ctl.chest_heading() - cmd.heading));
      facing_err_sum += chest_err;
      ++facing_ticks;
      m.facing_error_deg_max = std::max(m.facing_error_deg_max, chest_err * 180.0f / kPi);
      if (heading_event < 0.0f && heading_err > 0.5f) heading_event = t;
      if (heading_event >= 0.0f && m.heading_response_s < 0.0f && heading_err < 5.0f * kPi / 180.0f)
        m.heading_response_s = t - heading_event;
    }
    if (speed_event >= 0.0f && m.speed_response_s < 0.0f &&
        std::abs(ctl.speed() - speed_from) >= 0.9f * std::abs(speed_to - speed_from))
      m.speed_response_s = t - speed_event;
    if (o.record) {
      if (tick < record_ticks) {
        result.record.root.push_back(root);
        result.record.local.insert(result.record.local.end(), local.begin(), local.end());
      } else {
        result.record.truncated = true;
      }
    }
    if (cmd.arrived && ctl.state() == LocomotionState::kStanding &&
        next_retarget >= spec.retargets.size()) {
      m.arrived = true;
      break;
    }
  }
  // Hold the stand a little longer, still asked to face as it arrived:
  // nothing may move (standing_motion_mm).
  if (m.arrived) {
    const auto hold = static_cast<int64_t>(std::ceil(o.hold_after_arrival / o.dt - 1e-3));
    for (int64_t k = 0; k < hold; ++k) {
      GAIT_RETURN_IF_ERROR(ctl.tick(o.dt, Vec2(0.0f), last_heading));
      meter.add_tick(ctl, /*count=*/false);
    }
  }
  meter.finish(&m);
  result.record.dt = o.dt;
  m.time_s = static_cast<float>(static_cast<double>(ran) * o.dt);
  m.final_error_m = glm::length(ctl.position() - reference.back());
  m.arrived = m.arrived && m.final_error_m <= 0.15f;
  m.foot_skate_cm_s = m.ticks ? static_cast<float>(100.0 * skate / (m.ticks * o.dt)) : 0.0f;
  for (int ph = 0; ph < kFootPhaseCount; ++ph)
    m.foot_skate_phase_cm_s[ph] =
        m.ticks ? static_cast<float>(100.0 * skate_phase[ph] / (m.ticks * o.dt)) : 0.0f;
  m.foot_skate_stance_cm_s =
      m.ticks ? static_cast<float>(100.0 *
                                   (skate_phase[static_cast<int>(FootPhase::kLanding)] +
                                    skate_phase[static_cast<int>(FootPhase::kSupporting)] +
                                    skate_phase[static_cast<int>(FootPhase::kDeparting)]) /
                                   (m.ticks * o.dt))
              : 0.0f;
  m.path_error_mean_m = m.ticks ? static_cast<float>(path_err_sum / m.ticks) : 0.0f;
  m.facing_error_deg_mean =
      facing_ticks ? static_cast<float>(facing_err_sum / facing_ticks * 180.0 / kPi) : 0.0f;
  m.ik_failure_fraction = m.ticks ? static_cast<float>(ik_fail) / (kSideCount * m.ticks) : 0.0f;
  m.pop_ratio = pop / source_pop;
  m.mean_quality = m.ticks ? static_cast<float>(quality_sum / m.ticks) : 0.0f;
  return result;
}

namespace {

nlohmann::ordered_json measures_json(const FollowMeasures& m) {
  nlohmann::ordered_json j;
  j["arrived"] = m.arrived;
  j["final_error_m"] = m.final_error_m;
  j["time_s"] = m.time_s;
  j["expected_time_s"] = m.expected_time_s;
  j["path_length_m"] = m.path_length_m;
  j["foot_skate_cm_s"] = m.foot_skate_cm_s;
  j["foot_skate_stance_cm_s"] = m.foot_skate_stance_cm_s;
  j["foot_skate_contact_cm_s"] = m.foot_skate_contact_cm_s;
  {
    nlohmann::ordered_json by_phase;
    for (int ph = 0; ph < kFootPhaseCount; ++ph)
      by_phase[foot_phase_name(static_cast<FootPhase>(ph))] = m.foot_skate_phase_cm_s[ph];
    j["foot_skate_by_phase_cm_s"] = by_phase;
  }
  j["planted_drift_mm"] = m.planted_drift_mm;
  j["path_error_mean_m"] = m.path_error_mean_m;
  j["path_error_max_m"] = m.path_error_max_m;
  j["heading_response_s"] = m.heading_response_s;
  j["facing_error_deg_mean"] = m.facing_error_deg_mean;
  j["facing_error_deg_max"] = m.facing_error_deg_max;
  j["speed_response_s"] = m.speed_response_s;
  j["pop_ratio"] = m.pop_ratio;
  j["joint_speed_peak_ratio"] = m.joint_speed_peak_ratio;
  j["pop_ticks"] = m.pop_ticks;
  j["source_joint_speed_peak_mps"] = m.source_joint_speed_peak_mps;
  j["standing_motion_mm"] = m.standing_motion_mm;
  j["ik_failure_fraction"] = m.ik_failure_fraction;
  j["ik_max_residual_m"] = m.ik_max_residual_m;
  j["leg_collision_ticks"] = m.leg_collision_ticks;
  j["ground_penetration_m"] = m.ground_penetration_m;
  j["nan_count"] = m.nan_count;
  j["ticks"] = m.ticks;
  j["mean_quality"] = m.mean_quality;
  return j;
}

}  // namespace

std::string follow_report_json(const FollowMeasures& gait, const FollowMeasures* b0,
                               const FollowMeasures* b1, int indent) {
  nlohmann::ordered_json j = measures_json(gait);
  if (b0) j["baseline_b0"] = measures_json(*b0);
  if (b1) j["baseline_b1"] = measures_json(*b1);
  return j.dump(indent);
}

std::vector<PathSpec> standard_scenarios(int random_count) {
  std::vector<PathSpec> out;
  auto add = [&](std::string name, std::vector<Vec2> w, float speed) {
    PathSpec p;
    p.name = std::move(name);
    p.waypoints = std::move(w);
    p.speed = speed;
    out.push_back(p);
    return &out.back();
  };
  add("straight_10m", {{0.0f, 10.0f}}, 1.2f);
  add("corner_90", {{0.0f, 5.0f}, {5.0f, 5.0f}}, 1.2f);
  add("u_turn", {{0.0f, 5.0f}, {2.0f, 5.0f}, {2.0f, 0.0f}}, 1.0f);
  auto circle = [](float r, float laps, float sign) {
    // Starts at the origin heading +Z; centre at (sign * r, 0).
    std::vector<Vec2> w;
    const int n = static_cast<int>(48 * laps);
    for (int i = 1; i <= n; ++i) {
      const float a = 2.0f * kPi * i / 48.0f;
      w.push_back({sign * r * (1.0f - std::cos(a)), r * std::sin(a)});
    }
    return w;
  };
  add("circle_r1", circle(1.0f, 1.0f, 1.0f), 0.7f);
  add("circle_r2", circle(2.0f, 1.0f, -1.0f), 1.0f);
  add("circle_r5", circle(5.0f, 1.0f, 1.0f), 1.2f);
  {
    std::vector<Vec2> w = circle(2.0f, 1.0f, 1.0f);
    for (Vec2 p : circle(2.0f, 1.0f, -1.0f)) w.push_back(p);
    add("figure_8", w, 1.0f);
  }
  add("zigzag", {{1.5f, 2.0f}, {0.0f, 4.0f}, {1.5f, 6.0f}, {0.0f, 8.0f}}, 1.0f);
  {
    PathSpec* p = add("speed_changes", {{0.0f, 16.0f}}, 0.5f);
    p->speed_changes = {{3.0f, 1.8f}, {10.0f, 0.8f}};
  }
  {
    PathSpec* p = add("strafe_fixed_facing", {{3.0f, 0.0f}}, 0.3f);
    p->facing = 0.0f;  // face +Z, walk along +X
  }
  {
    // Walking along +Z with the chest turned 60 degrees left, at 1.2 m/s,
    // and 90 degrees right at 0.6 m/s.
    PathSpec* p = add("strafe_60_at_1.2", {{0.0f, 8.0f}}, 1.2f);
    p->facing = 60.0f * kPi / 180.0f;
    p = add("strafe_90_at_0.6", {{0.0f, 5.0f}}, 0.6f);
    p->facing = -0.5f * kPi;
    // Backing 5 m along +Z while facing -Z: the backward walk.
    p = add("backward_0.6", {{0.0f, 5.0f}}, 0.6f);
    p->facing = kPi;
  }
  {
    // Clicked targets that change the direction by 90 and 180 degrees
    // after 4 s of walking along +Z (the walk is near (0, 4.7) by then).
    PathSpec* p = add("turn_90", {{0.0f, 20.0f}}, 1.2f);
    p->retargets = {{4.0f, Vec2(6.0f, 4.7f)}};
    p = add("turn_180", {{0.0f, 20.0f}}, 1.2f);
    p->retargets = {{4.0f, Vec2(0.0f, -2.0f)}};
  }
  for (int seed = 1; seed <= random_count; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_real_distribution<float> pos(-6.0f, 6.0f), sp(0.8f, 1.4f);
    std::vector<Vec2> w;
    for (int i = 0; i < 3; ++i) w.push_back({pos(rng), pos(rng)});
    add("clicks_seed_" + std::to_string(seed), w, sp(rng));
  }
  return out;
}

}  // namespace gait
