#include "gait/runtime/path_follower.h"

#include <algorithm>
#include <cmath>

#include "gait/runtime/controller.h"

namespace gait {
namespace {

// Closest point on segment ab to p, as the parameter t in [0, 1].
float project(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 d = b - a;
  const float len2 = glm::dot(d, d);
  return len2 > 0.0f ? std::clamp(glm::dot(p - a, d) / len2, 0.0f, 1.0f) : 0.0f;
}

}  // namespace

float distance_to_polyline(std::span<const Vec2> pts, Vec2 p) {
  if (pts.empty()) return 0.0f;
  if (pts.size() == 1) return glm::length(p - pts[0]);
  float best = 1e30f;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const float t = project(pts[i], pts[i + 1], p);
    best = std::min(best, glm::length(p - (pts[i] + (pts[i + 1] - pts[i]) * t)));
  }
  return best;
}

PathFollower::PathFollower(const PathFollowerSettings& settings, std::pmr::memory_resource* memory)
    : settings_(settings), points_(memory), cumulative_(memory) {}

Status PathFollower::set_path(Vec2 from, std::span<const Vec2> waypoints) {
  if (waypoints.empty())
    return {StatusCode::kInvalidArgument, "path: give at least one waypoint"};
  auto finite = [](Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); };
  if (!finite(from))
    return {StatusCode::kInvalidArgument, "path: the start position is not finite"};
  for (size_t i = 0; i < waypoints.size(); ++i)
    if (!finite(waypoints[i]))
      return {StatusCode::kInvalidArgument,
              "path: waypoint " + std::to_string(i) + " is not finite"};
  points_.assign(1, from);
  for (Vec2 w : waypoints)
    if (glm::length(w - points_.back()) > 1e-4f) points_.push_back(w);
  if (points_.size() < 2) points_.push_back(from);  // already there
  cumulative_.assign(points_.size(), 0.0f);
  for (size_t i = 1; i < points_.size(); ++i)
    cumulative_[i] = cumulative_[i - 1] + glm::length(points_[i] - points_[i - 1]);
  segment_ = 0;
  look_segment_ = 0;
  arrived_ = false;
  return Status::Ok();
}

FollowCommand PathFollower::update(Vec2 position, float stopping_distance) {
  FollowCommand cmd;
  cmd.heading = last_heading_;
  if (points_.size() < 2 || arrived_) {
    cmd.arrived = arrived_ || points_.size() < 2;
    if (settings_.facing) cmd.heading = *settings_.facing;
    return cmd;
  }
  const int last_seg = static_cast<int>(points_.size()) - 2;
  // Progress: the closest point on the current or a later segment (never go
  // back, so a path that crosses itself is followed in order). The next
  // segment takes over only near the current one's end, so a path that
  // passes close to a later part of itself is not cut short, and only when
  // it is closer by more than kTakeOver (or by half its length when shorter:
  // a dense path of tiny segments still advances). Each step moves segment_
  // forward for good, so over a whole walk the steps are at most the
  // segment count: amortized O(1) per update.
  auto closest = [&](int i, float* s_at) {
    const float t = project(points_[i], points_[i + 1], position);
    *s_at = cumulative_[i] + t * (cumulative_[i + 1] - cumulative_[i]);
    return glm::length(position - (points_[i] + (points_[i + 1] - points_[i]) * t));
  };
  constexpr float kTakeOver = 1e-4f;  // m
  float best_s = 0.0f;
  float best_d = closest(segment_, &best_s);
  while (segment_ < last_seg &&
         glm::length(points_[segment_ + 1] - position) < settings_.lookahead) {
    float s_next = 0.0f;
    const float d_next = closest(segment_ + 1, &s_next);
    const float margin =
        std::min(kTakeOver, 0.5f * (cumulative_[segment_ + 2] - cumulative_[segment_ + 1]));
    if (!(d_next < best_d - margin)) break;
    ++segment_;
    best_d = d_next;
    best_s = s_next;
  }
  const float total = cumulative_.back();
  const Vec2 end = points_.back();
  const float to_end = glm::length(end - position);
  cmd.remaining = std::max(total - best_s, to_end * (segment_ == last_seg ? 1.0f : 0.0f));
  // Arrived: on the last segment within arrive_radius of the end, or, on
  // any segment, within the stopping distance of the end both in a straight
  // line and along the path (a path that passes near its own end is not cut
  // short; a dense path's last segment may be shorter than the last step).
  const float stop_reach = stopping_distance + settings_.arrive_radius;
  if ((segment_ == last_seg && to_end < settings_.arrive_radius) ||
      (to_end < stop_reach && total - best_s < stop_reach)) {
    arrived_ = true;
    cmd.arrived = true;
    if (settings_.facing) cmd.heading = *settings_.facing;
    return cmd;
  }
  // The lookahead point along the path.
  const float s_look = std::min(total, best_s + settings_.lookahead);
  // The first segment at or after segment_ that reaches s_look, found from
  // the last answer: s_look moves forward with the walk (back only within
  // one segment), so this is amortized O(1) too.
  int k = std::max(look_segment_, segment_);
  while (k < last_seg && cumulative_[k + 1] < s_look) ++k;
  while (k > segment_ && cumulative_[k] >= s_look) --k;
  look_segment_ = k;
  const float seg_len = cumulative_[k + 1] - cumulative_[k];
  const float t = seg_len > 0.0f ? (s_look - cumulative_[k]) / seg_len : 1.0f;
  Vec2 look = points_[k] + (points_[k + 1] - points_[k]) * t;
  if (total - best_s < settings_.lookahead) look = end;
  Vec2 dir = look - position;
  const float dl = glm::length(dir);
  dir = dl > 1e-6f ? dir / dl : Vec2(0.0f, 1.0f);
  // Speed: cruise, slowed into corners and ramped down before the end.
  float speed = settings_.speed;
  if (k > segment_ || (k == segment_ && k < last_seg &&
                       cumulative_[k + 1] - best_s < settings_.lookahead)) {
    const int c = std::min(segment_ + 1, last_seg);
    const Vec2 a = glm::normalize(points_[c] - points_[c - 1 >= 0 ? c - 1 : 0] + Vec2(1e-9f));
    const Vec2 b = glm::normalize(points_[c + 1] - points_[c] + Vec2(1e-9f));
    const float bend = std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f));  // 0..pi
    const float f = 1.0f - (1.0f - settings_.corner_slowdown) * std::min(1.0f, bend / (0.5f * kPi));
    speed *= f;
  }
  const float remaining = total - best_s;
  if (remaining < settings_.slow_radius)
    speed = std::max(settings_.min_speed, speed * remaining / settings_.slow_radius);
  speed = std::min(speed, settings_.speed);
  cmd.velocity = dir * speed;
  cmd.heading = settings_.facing ? *settings_.facing : std::atan2(dir.x, dir.y);
  last_heading_ = cmd.heading;
  return cmd;
}

FollowCommand PathFollower::command_for(Controller& controller) {
  FollowCommand cmd = update(controller.position(), controller.stopping_distance());
  // Slower than the slowest walk of the controller's quality space, the
  // controller would stand and never arrive: ask for that walk.
  const float speed = glm::length(cmd.velocity);
  const float slowest = controller.slowest_walk();
  if (speed > 0.0f && speed < slowest) cmd.velocity *= 1.0001f * slowest / speed;  // not below by round-off
  if (cmd.arrived && has_path()) controller.set_stop_target(points_.back());
  // Arrived without a fixed facing: stand facing as it comes to a stand,
  // rather than turn in place back to the way the last step was going.
  if (cmd.arrived && !settings_.facing) cmd.heading = controller.chest_heading();
  return cmd;
}

Status PathFollower::step(Controller& controller, float dt, FollowCommand* command) {
  const FollowCommand cmd = command_for(controller);
  if (command) *command = cmd;
  return controller.tick(dt, cmd.velocity, cmd.heading);
}

}  // namespace gait
