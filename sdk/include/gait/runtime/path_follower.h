// PathFollower: turns waypoints (or one clicked target) into the desired
// velocity and heading a Controller takes each tick:
// pure pursuit along the polyline with a lookahead that anticipates
// corners, slowing on arrival and stopping at the end.
#pragma once

#include <memory_resource>
#include <optional>
#include <span>
#include <vector>

#include "gait/core/math.h"
#include "gait/core/status.h"

namespace gait {

class Controller;

struct PathFollowerSettings {
  float speed = 1.2f;         // cruise speed (m/s)
  float lookahead = 0.7f;     // m ahead along the path that is steered at
  float slow_radius = 1.0f;   // m before the end where the speed ramps down
  float min_speed = 0.3f;     // m/s floor of the ramp, until the stop
  float arrive_radius = 0.08f;  // m: closer than this to the end = arrived
  float corner_slowdown = 0.4f; // speed factor at a 90-degree corner (1 = none)
  // Fixed facing (rad) for strafing; empty = face along the velocity.
  std::optional<float> facing;
};

struct FollowCommand {
  Vec2 velocity{0.0f};  // world (x, z), m/s
  float heading = 0.0f;  // rad
  bool arrived = false;
  float remaining = 0.0f;  // m along the path to the end
};

class PathFollower {
 public:
  // Its arrays (the path) come from `memory`, which must outlive it.
  explicit PathFollower(const PathFollowerSettings& settings = {},
                        std::pmr::memory_resource* memory = std::pmr::get_default_resource());
  // Waypoints to visit in order, starting from `from` (the character's
  // position). Finite values only; at least one waypoint.
  Status set_path(Vec2 from, std::span<const Vec2> waypoints);
  Status set_target(Vec2 from, Vec2 target) { return set_path(from, std::span(&target, 1)); }
  void set_settings(const PathFollowerSettings& s) { settings_ = s; }
  const PathFollowerSettings& settings() const { return settings_; }
  std::span<const Vec2> points() const { return points_; }
  bool has_path() const { return points_.size() >= 2; }
  // Bytes its arrays hold (by capacity), besides the object.
  size_t memory_size() const {
    return points_.capacity() * sizeof(Vec2) + cumulative_.capacity() * sizeof(float);
  }

  // The command for a character at `position` that needs `stopping_distance`
  // metres to come to a stand (Controller::stopping_distance()).
  FollowCommand update(Vec2 position, float stopping_distance = 0.0f);
  // update() from the controller's state; on arrival the controller is told
  // where the path ends (Controller::set_stop_target), so that its last step
  // lands there, and without a fixed facing it is asked to face as its
  // chest does (Controller::chest_heading()), so that it stands as it
  // arrives instead of turning in place. A speed below the controller's
  // slowest walk (Controller::slowest_walk(), at which it would stand) is
  // raised to it. What step() does before it ticks.
  FollowCommand command_for(Controller& controller);
  // command_for(controller), then controller.tick(dt, ...).
  Status step(Controller& controller, float dt, FollowCommand* command = nullptr);

 private:
  PathFollowerSettings settings_;
  std::pmr::vector<Vec2> points_;  // from, then the waypoints
  std::pmr::vector<float> cumulative_;  // arc length at each point
  int segment_ = 0;               // progress: current segment index
  int look_segment_ = 0;          // segment of the last lookahead point
  float last_heading_ = 0.0f;
  bool arrived_ = false;
};

// Distance (m) from p to the polyline.
float distance_to_polyline(std::span<const Vec2> points, Vec2 p);

}  // namespace gait
