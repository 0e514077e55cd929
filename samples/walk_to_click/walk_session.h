// The walk_to_click sample's simulation, without any window: loading and
// baking a character in the background, one Controller steered by a
// PathFollower toward clicked targets, and a record of every target (how
// close the character came) for the state file and the test.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "gait/offline/bake.h"
#include "gait/offline/character.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/quality_report.h"
#include "gait/runtime/controller.h"
#include "gait/runtime/motion_asset.h"
#include "gait/runtime/param_index.h"
#include "gait/runtime/path_follower.h"

namespace gait::sample {

// What to load: a glTF/BVH file, or the built-in walker when `path` is empty.
struct LoadRequest {
  std::string path;
  std::string clip;  // glTF animation name (empty = the importer's choice)
  std::string legs;  // leg map override, the `gait --legs` form
  ParamBox box;      // the bake grid
};

// Everything a load produces; immutable once handed over.
struct LoadedCharacter {
  Character character;
  CycleAnalysis analysis;
  BakeStats bake_stats;
  std::shared_ptr<const MotionAsset> asset;
  std::vector<MapImage> maps;  // render_quality_maps of the bake
  float load_seconds = 0.0f;   // import + analysis + bake
};

// Runs import, leg detection, cycle analysis and the bake on a worker
// thread, so the window stays responsive and shows the progress.
class BackgroundLoader {
 public:
  ~BackgroundLoader();
  // Starts a load; refused (false) while one is running.
  bool start(const LoadRequest& request);
  bool busy() const { return busy_.load(); }
  // Bake progress in [0, 1] and the current step ("importing", "baking").
  float progress() const;
  std::string stage() const;
  // The finished load, once (then empty until the next start()).
  std::optional<Result<std::shared_ptr<const LoadedCharacter>>> take();

 private:
  void run(LoadRequest request);
  std::thread worker_;
  std::atomic<bool> busy_{false};
  std::atomic<int> done_{0}, total_{1};
  mutable std::mutex mutex_;
  std::string stage_;
  std::optional<Result<std::shared_ptr<const LoadedCharacter>>> result_;
};

// One clicked target and how the walk did with it.
struct TargetRecord {
  Vec2 position{0.0f};     // world (x, z), m
  bool waypoint = false;   // appended with shift
  float clicked_at = 0.0f; // clock (s)
  float closest = 1e30f;   // closest approach of the root (m) since the click
  float reached_at = -1.0f;  // clock when passed or arrived at (s); -1 = not yet
  bool replaced = false;   // a plain click dropped it before it was reached
};

// A footstep, from the controller's plant events: where the foot was put
// down and which way the body faced then.
struct Footprint {
  Side side = Side::kLeft;
  Vec3 position{0.0f};  // world contact point (y = 0), m
  float heading = 0.0f; // body yaw at the plant (rad)
  float time = 0.0f;    // clock (s)
};

struct SessionSettings {
  float min_quality = 0.0f;  // every valid sample (ParamIndexOptions' default)
  PathFollowerSettings follower;  // speed = the maximum speed, facing mode
};

class WalkSession {
 public:
  // Takes a loaded character: builds the index at settings.min_quality and
  // a controller standing at the origin.
  Status start(std::shared_ptr<const LoadedCharacter> loaded, const SessionSettings& settings);
  bool ready() const { return controller_ != nullptr; }

  // The controllable quality: rebuilds the index and carries the character
  // over to a new controller (same position and facing, feet re-planted).
  Status set_min_quality(float q);
  void set_follower(const PathFollowerSettings& s);
  const SessionSettings& settings() const { return settings_; }

  // A click on the ground at clock `now`: a new target, or (append) one
  // more waypoint after those not yet passed.
  Status click(Vec2 ground, bool append, float now);
  void clear_path();
  // Advances the character by dt (s); `now` is the clock after the step.
  Status update(float dt, float now);

  const Controller& controller() const { return *controller_; }
  const PathFollower& follower() const { return follower_; }
  const LoadedCharacter& loaded() const { return *loaded_; }
  const std::shared_ptr<const ParamIndex>& index() const { return index_; }
  const std::vector<TargetRecord>& targets() const { return targets_; }
  // Waypoints still ahead, in order (the last one is the target).
  std::vector<Vec2> pending() const;
  const FollowCommand& last_command() const { return command_; }
  // Positions of the root, one every 5 cm walked (for the trail overlay).
  const std::vector<Vec2>& trail() const { return trail_; }
  // The last footsteps (at most kMaxFootprints), oldest first.
  static constexpr size_t kMaxFootprints = 400;
  const std::vector<Footprint>& footprints() const { return footprints_; }

  // The character's state for --state-out.
  nlohmann::json state_json() const;

 private:
  Status replan(Vec2 from);
  std::shared_ptr<const LoadedCharacter> loaded_;
  SessionSettings settings_;
  std::shared_ptr<const ParamIndex> index_;
  std::unique_ptr<Controller> controller_;
  PathFollower follower_;
  FollowCommand command_;
  std::vector<TargetRecord> targets_;
  // Indices into targets_ of the current path's waypoints, in order, and
  // the arc length from each to the end of the path (m).
  std::vector<int> path_targets_;
  std::vector<float> to_end_;
  std::vector<Vec2> trail_;
  std::vector<Footprint> footprints_;
  long footprints_total_ = 0;
};

}  // namespace gait::sample
