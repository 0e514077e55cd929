// Path following, measured (docs/architecture.md, "Measures"): drive a Controller along a
// path with a PathFollower at a fixed tick and record foot skate, planted
// drift, path error, arrival, responsiveness, pops, IK failures, leg
// collisions and ground penetration. Used by `gait follow`, the automated
// path-following tests and docs/path-following.md.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gait/core/status.h"
#include "gait/runtime/controller.h"
#include "gait/runtime/path_follower.h"

namespace gait {

// A path as the `gait follow` JSON gives it, plus optional speed changes.
struct PathSpec {
  std::string name;
  std::vector<Vec2> waypoints;
  float speed = 1.2f;
  std::optional<float> facing;  // fixed facing (strafe), rad
  // Speed schedule: from arc length s (m) on, cruise at the given speed.
  std::vector<std::pair<float, float>> speed_changes;
  // Extra targets given later (click sequences): at time t (s) the path is
  // replaced by a straight walk to the target.
  std::vector<std::pair<float, Vec2>> retargets;
};

// The speeds a path file may ask for (m/s): at least the controller's
// default stand speed (below it a character stands still and never
// arrives), at most 10.
inline constexpr float kMinPathSpeed = 0.05f;
inline constexpr float kMaxPathSpeed = 10.0f;

// Parses {"waypoints": [[x, z], ...], "speed": m/s, "facing": null | rad}:
// at least one waypoint of two finite numbers (metres, within 1000 km),
// speed in [kMinPathSpeed, kMaxPathSpeed] (default 1.2), facing null or a
// finite angle. Any other key, or a key given twice, is refused. Errors are
// kParseError "<source>:<line>:<column>: ..." (the column counts bytes),
// pointing at the key or the waypoint that is wrong, or at the syntax error.
Result<PathSpec> parse_path_json(const std::string& text, const std::string& source_name);
// Reads the file and parses it: kNotFound for a missing file, kIoError for
// one that is not a regular file or cannot be read.
Result<PathSpec> load_path_json(const std::string& path);

// The longest walk simulate_follow() simulates (s): a day and a bit, i.e.
// 100 km at 1.2 m/s, 6 million ticks at 60 Hz.
inline constexpr float kMaxFollowTime = 100000.0f;
// The default time limit of a walk (s): 3 x (length / speed) + 8, at most
// kMaxFollowTime.
float default_follow_time(float path_length_m, float speed_mps);

struct FollowOptions {
  float dt = 1.0f / 60.0f;    // tick (s), 0.0001..1
  // After arrival, ticks that hold the stand this long (s), measured for
  // standing_motion_mm alone; 0..60.
  float hold_after_arrival = 0.5f;
  // Simulated time limit (s), at most kMaxFollowTime; 0 = default_follow_time().
  float max_time = 0.0f;
  ControllerSettings controller;
  PathFollowerSettings follower;  // speed and facing come from the PathSpec
  bool record = false;        // keep every tick's pose (for export) ...
  float record_max_time = 600.0f;  // ... for at most this long (s); then FollowRecord::truncated
};

struct FollowMeasures {
  bool arrived = false;
  float final_error_m = 0.0f;     // root to the last waypoint at the end
  float time_s = 0.0f;            // until arrival (or max_time)
  float expected_time_s = 0.0f;   // path length / speed
  float path_length_m = 0.0f;
  float foot_skate_cm_s = 0.0f;   // soft-weighted, per second (H = 3.3 cm)
  // The same sum split by the phase of the foot the point belongs to (index:
  // FootPhase; Flying, Landing, Supporting, Departing), each divided by the
  // whole run's time, so the four add up to foot_skate_cm_s. Flying is the
  // animation's own swing passing low; the rest is what foot repair controls.
  float foot_skate_phase_cm_s[kFootPhaseCount] = {0.0f, 0.0f, 0.0f, 0.0f};
  // Landing + Supporting + Departing: the skate of feet in contact.
  float foot_skate_stance_cm_s = 0.0f;
  // The skate of the point the source has on the ground (the measure of
  // planted feet): the ankle in Landing, ankle and toe in Supporting, the
  // toe in Departing, soft-weighted as foot_skate_cm_s, summed per foot,
  // over the ticks at both ends of which that point is in contact.
  float foot_skate_contact_cm_s = 0.0f;
  // Joint speeds in the world: the largest of any joint in any tick, over
  // the source's own largest when it walks straight at its own speed (at
  // the same tick); and the ticks with a joint faster than 1.5 x that peak.
  float joint_speed_peak_ratio = 0.0f;
  int pop_ticks = 0;
  float source_joint_speed_peak_mps = 0.0f;
  // The largest motion of any joint (mm) after the controller reports
  // standing, until it walks again (the hold after arrival included).
  float standing_motion_mm = 0.0f;
  float planted_drift_mm = 0.0f;  // largest ankle motion while Supporting
  float path_error_mean_m = 0.0f;
  float path_error_max_m = 0.0f;
  float heading_response_s = -1.0f;  // after a corner: to within 5 deg (-1: none)
  // The chest's facing (Controller::chest_heading()) against the one the
  // walk is asked for (the path's fixed facing, or the follower's heading),
  // per tick until arrival: mean and largest, degrees.
  float facing_error_deg_mean = 0.0f;
  float facing_error_deg_max = 0.0f;
  float speed_response_s = -1.0f;    // after a speed change: to 90 % (-1: none)
  float pop_ratio = 0.0f;         // largest joint angular-velocity change / source's
  float ik_failure_fraction = 0.0f;  // ticks with an ankle residual > 1 mm
  float ik_max_residual_m = 0.0f;
  int leg_collision_ticks = 0;    // ticks with leg capsules interpenetrating
  float ground_penetration_m = 0.0f;  // deepest foot point below the floor
  int nan_count = 0;              // non-finite outputs seen
  int ticks = 0;
  float mean_quality = 0.0f;
};

struct FollowRecord {
  float dt = 0.0f;
  std::vector<Transform> root;    // per tick
  std::vector<Transform> local;   // per tick, joint_count each
  bool truncated = false;         // the walk went on past FollowOptions::record_max_time
};

struct FollowResult {
  FollowMeasures measures;
  FollowRecord record;  // when FollowOptions::record
};

// Walks the path at a fixed tick until the character stands at its end or
// the time limit. Errors: kInvalidArgument for a null index, dt or max_time
// out of range, or a path speed (or speed change) below the controller's
// stand_speed (the character would never move); the Controller's and
// PathFollower's own errors. Work is O(ticks x joints) plus O(waypoints):
// path progress and the path-error measure cost amortized O(1) and
// O(log waypoints) per tick.
Result<FollowResult> simulate_follow(std::shared_ptr<const ParamIndex> index, const PathSpec& path,
                                     const FollowOptions& options = {});

// The report JSON of `gait follow`: the Gait measures, plus baseline_b0 and
// baseline_b1 when given.
std::string follow_report_json(const FollowMeasures& gait, const FollowMeasures* b0,
                               const FollowMeasures* b1, int indent = 2);

// The standard scenarios of the path-following suite:
// straight, corner, U-turn, circles r = 1, 2, 5 m, figure-8, zigzag, speed
// changes, strafe, strafes facing 60 degrees at 1.2 m/s and 90 at 0.6, a
// walk backward at 0.6, clicks that turn 90 and 180 degrees, and
// `random_count` random click sequences from fixed seeds.
std::vector<PathSpec> standard_scenarios(int random_count = 20);

}  // namespace gait
