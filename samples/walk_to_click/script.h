// Click scripts of the walk_to_click sample (--script FILE): timed clicks
// and view commands, replayed as if a user gave them. The format is in
// README.md ("Click scripts"); one command a line:
//
//   <time_s> click <x> <z>                 set the target at world (x, z) (m)
//   <time_s> shift-click <x> <z>           append a waypoint at world (x, z)
//   <time_s> click-screen <px> <py>        set the target under a window pixel
//   <time_s> shift-click-screen <px> <py>  append the waypoint under a pixel
//   <time_s> camera <yaw_deg> <pitch_deg> <distance_m> [<x> <z>]
//   <time_s> follow on|off                 camera follows the character
//   <time_s> overlay <name>|all on|off
//   <time_s> facing path|fixed [<deg>]
//   <time_s> face <x> <z> | face off       keep the chest toward world (x, z)
//                                          while walking (as holding L does
//                                          toward the mouse), or stop
//   <time_s> speed <m/s>
//   <time_s> screenshot <file.png>
//   <time_s> quit
//
// Times are seconds on the sample's clock, counted from the moment the
// character is ready (after the bake), in non-decreasing order. '#' starts
// a comment; blank lines are ignored.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gait/core/math.h"
#include "gait/core/status.h"

namespace gait::sample {

enum class ScriptOp {
  kClick,        // a = world (x, z)
  kShiftClick,   // a = world (x, z)
  kClickScreen,  // a = window pixel (x, y), top-left origin
  kShiftClickScreen,
  kCamera,       // yaw, pitch (rad), distance (m), optional target a
  kFollow,       // on
  kOverlay,      // name, on
  kFacing,       // fixed (on), angle (rad)
  kFace,         // on: face world point a; off: stop
  kSpeed,        // value (m/s)
  kScreenshot,   // name = file
  kQuit,
};

struct ScriptCommand {
  float time = 0.0f;  // s
  ScriptOp op = ScriptOp::kQuit;
  Vec2 a{0.0f};
  bool has_a = false;
  float yaw = 0.0f, pitch = 0.0f, distance = 0.0f;
  float value = 0.0f;
  bool on = false;
  std::string name;
  int line = 0;  // 1-based line in the script, for messages
};

// Names accepted by "overlay".
inline constexpr const char* kOverlayNames[] = {"phase",  "locks",   "ik",      "capsules",
                                                "path",   "params",  "quality", "region",
                                                "shadow", "skeleton"};

// Parses a script; errors name the source, the line and what was expected.
Result<std::vector<ScriptCommand>> parse_script(const std::string& text,
                                                const std::string& source_name);
Result<std::vector<ScriptCommand>> load_script(const std::string& path);

// Hands out the commands whose time has come, in order.
class ScriptPlayer {
 public:
  explicit ScriptPlayer(std::vector<ScriptCommand> commands = {})
      : commands_(std::move(commands)) {}
  // The next command due at clock `now` (s), if any; call until empty.
  std::optional<ScriptCommand> next_due(float now) {
    if (next_ >= commands_.size() || commands_[next_].time > now) return std::nullopt;
    return commands_[next_++];
  }
  bool finished() const { return next_ >= commands_.size(); }
  bool empty() const { return commands_.empty(); }

 private:
  std::vector<ScriptCommand> commands_;
  size_t next_ = 0;
};

}  // namespace gait::sample
