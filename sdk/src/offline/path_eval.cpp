#include "gait/offline/path_eval.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "gait/runtime/capsule.h"

namespace gait {
namespace {

constexpr float kSkateHeight = 0.033f;  // H of the soft-weighted skate (m)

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

}  // namespace

Result<FollowResult> simulate_follow(std::shared_ptr<const ParamIndex> index, const PathSpec& spec,
                                     const FollowOptions& o) {
  if (!index) return Status{StatusCode::kInvalidArgument, "follow: the ParamIndex is null"};
  if (!(o.dt > 0.0f) || !std::isfinite(o.dt))
    return Status{StatusCode::kInvalidArgument, "follow: dt must be positive"};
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
  const float max_time = o.max_time > 0.0f ? o.max_time : 3.0f * m.expected_time_s + 8.0f;

  // Reference heights of the contact points: their lowest in the cycle.
  int tip[kSideCount];
  float base_ankle[kSideCount], base_tip[kSideCount];
  for (int s = 0; s < kSideCount; ++s) {
    const LegJoints& l = cyc.legs.legs[s];
    tip[s] = asset.leg(static_cast<Side>(s)).tip;
    base_ankle[s] = base_tip[s] = 1e9f;
    for (int f = 0; f < cyc.frame_count; ++f) {
      base_ankle[s] = std::min(base_ankle[s], asset.model(f)[l.foot].translation.y);
      if (tip[s] != kNoJoint)
        base_tip[s] = std::min(base_tip[s], asset.model(f)[tip[s]].translation.y);
    }
    if (tip[s] == kNoJoint) base_tip[s] = base_ankle[s];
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
  double skate = 0.0, path_err_sum = 0.0, quality_sum = 0.0;
  double skate_phase[kFootPhaseCount] = {0.0, 0.0, 0.0, 0.0};  // by the foot's phase
  int ik_fail = 0;
  size_t next_speed = 0, next_retarget = 0;
  float t = 0.0f;
  float pop = 0.0f;
  // Responsiveness bookkeeping.
  float heading_event = -1.0f, speed_event = -1.0f, speed_from = 0.0f, speed_to = 0.0f;
  for (int tick = 0; t < max_time; ++tick, t += o.dt) {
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
      ++next_retarget;
    }
    FollowCommand cmd;
    GAIT_RETURN_IF_ERROR(follower.step(ctl, o.dt, &cmd));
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
    // Feet: skate, drift, ground, IK.
    for (int s = 0; s < kSideCount; ++s) {
      const LegJoints& l = cyc.legs.legs[s];
      const Vec3 pts[2] = {transform_point(root, model[l.foot].translation),
                           transform_point(root, model[tip[s] != kNoJoint ? tip[s] : l.foot].translation)};
      const float base[2] = {base_ankle[s], base_tip[s]};
      const FootState& f = ctl.foot(static_cast<Side>(s));
      for (int p = 0; p < 2; ++p) {
        const float h = pts[p].y - base[p];
        m.ground_penetration_m = std::max(m.ground_penetration_m, -h);
        if (tick > 0 && h < kSkateHeight) {
          const Vec3 d = pts[p] - prev_pts[s][p];
          const float v = std::hypot(d.x, d.z) / o.dt;
          const float sk = v * (2.0f - std::exp2(std::max(h, 0.0f) / kSkateHeight)) * o.dt;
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
        const LegGeometry& g = asset.leg(static_cast<Side>(s));
        const Vec3 hip = model[l.upper].translation, knee = model[l.lower].translation,
                   ankle = model[l.foot].translation,
                   toe = model[tip[s] != kNoJoint ? tip[s] : l.foot].translation;
        caps[s][0] = {hip, knee, g.thigh_radius};
        caps[s][1] = {knee, ankle, g.shin_radius};
        caps[s][2] = {ankle, toe, g.foot_radius};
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
    const float err = distance_to_polyline(reference, ctl.position());
    path_err_sum += err;
    m.path_error_max_m = std::max(m.path_error_max_m, err);
    const float facing = yaw_of(root.rotation);
    const float heading_err = std::abs(wrap_angle(cmd.heading - facing));
    if (!cmd.arrived) {
      if (heading_event < 0.0f && heading_err > 0.5f) heading_event = t;
      if (heading_event >= 0.0f && m.heading_response_s < 0.0f && heading_err < 5.0f * kPi / 180.0f)
        m.heading_response_s = t - heading_event;
    }
    if (speed_event >= 0.0f && m.speed_response_s < 0.0f &&
        std::abs(ctl.speed() - speed_from) >= 0.9f * std::abs(speed_to - speed_from))
      m.speed_response_s = t - speed_event;
    if (o.record) {
      result.record.root.push_back(root);
      result.record.local.insert(result.record.local.end(), local.begin(), local.end());
    }
    if (cmd.arrived && ctl.state() == LocomotionState::kStanding &&
        next_retarget >= spec.retargets.size()) {
      m.arrived = true;
      t += o.dt;
      break;
    }
  }
  result.record.dt = o.dt;
  m.time_s = t;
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
  j["speed_response_s"] = m.speed_response_s;
  j["pop_ratio"] = m.pop_ratio;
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
