#include "script.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace gait::sample {
namespace {

constexpr float kDegToRad = kPi / 180.0f;

Status line_error(const std::string& source, int line, const std::string& what) {
  return {StatusCode::kParseError, source + ":" + std::to_string(line) + ": " + what};
}

// One finite number, the whole word.
bool to_number(const std::string& word, float* out) {
  char* end = nullptr;
  const float v = std::strtof(word.c_str(), &end);
  if (word.empty() || end == word.c_str() || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool to_on_off(const std::string& w, bool* on) {
  if (w == "on") *on = true;
  else if (w == "off") *on = false;
  else return false;
  return true;
}

}  // namespace

Result<std::vector<ScriptCommand>> parse_script(const std::string& text,
                                                const std::string& source) {
  std::vector<ScriptCommand> out;
  std::istringstream lines(text);
  std::string raw;
  int line_no = 0;
  float last_time = 0.0f;
  while (std::getline(lines, raw)) {
    ++line_no;
    if (const size_t hash = raw.find('#'); hash != std::string::npos) raw.resize(hash);
    std::istringstream in(raw);
    std::vector<std::string> w;
    for (std::string s; in >> s;) w.push_back(s);
    if (w.empty()) continue;  // blank or comment
    ScriptCommand c;
    c.line = line_no;
    auto err = [&](const std::string& what) { return line_error(source, line_no, what); };
    if (!to_number(w[0], &c.time) || c.time < 0.0f)
      return err("expected a time in seconds (>= 0) first, found '" + w[0] + "'");
    if (c.time < last_time)
      return err("times must not decrease (" + w[0] + " after " + std::to_string(last_time) + ")");
    last_time = c.time;
    if (w.size() < 2) return err("expected a command after the time");
    const std::string& op = w[1];
    const std::vector<std::string> args(w.begin() + 2, w.end());
    auto arg_count = [&](size_t lo, size_t hi, const std::string& expected) -> Status {
      if (args.size() < lo || args.size() > hi)
        return err(op + ": expected " + expected + ", found " + std::to_string(args.size()) +
                   " argument(s)");
      return Status::Ok();
    };
    auto number = [&](size_t i, float* v, const std::string& what) -> Status {
      if (!to_number(args[i], v))
        return err(op + ": expected " + what + " as a number, found '" + args[i] + "'");
      return Status::Ok();
    };
    if (op == "click" || op == "shift-click" || op == "click-screen" ||
        op == "shift-click-screen") {
      const bool screen = op.find("screen") != std::string::npos;
      c.op = op == "click"                ? ScriptOp::kClick
             : op == "shift-click"        ? ScriptOp::kShiftClick
             : op == "click-screen"       ? ScriptOp::kClickScreen
                                          : ScriptOp::kShiftClickScreen;
      const char* what = screen ? "window pixel x and y" : "world x and z in metres";
      GAIT_RETURN_IF_ERROR(arg_count(2, 2, what));
      GAIT_RETURN_IF_ERROR(number(0, &c.a.x, screen ? "pixel x" : "x"));
      GAIT_RETURN_IF_ERROR(number(1, &c.a.y, screen ? "pixel y" : "z"));
      c.has_a = true;
    } else if (op == "camera") {
      c.op = ScriptOp::kCamera;
      if (args.size() != 3 && args.size() != 5)
        return err("camera: expected yaw (deg), pitch (deg), distance (m) and optionally a "
                   "target x and z, found " + std::to_string(args.size()) + " argument(s)");
      GAIT_RETURN_IF_ERROR(number(0, &c.yaw, "yaw"));
      GAIT_RETURN_IF_ERROR(number(1, &c.pitch, "pitch"));
      GAIT_RETURN_IF_ERROR(number(2, &c.distance, "distance"));
      if (!(c.distance > 0.0f)) return err("camera: the distance must be > 0, found " + args[2]);
      c.yaw *= kDegToRad;
      c.pitch *= kDegToRad;
      if (args.size() == 5) {
        GAIT_RETURN_IF_ERROR(number(3, &c.a.x, "target x"));
        GAIT_RETURN_IF_ERROR(number(4, &c.a.y, "target z"));
        c.has_a = true;
      }
    } else if (op == "follow") {
      c.op = ScriptOp::kFollow;
      GAIT_RETURN_IF_ERROR(arg_count(1, 1, "on or off"));
      if (!to_on_off(args[0], &c.on)) return err("follow: expected on or off, found '" + args[0] + "'");
    } else if (op == "overlay") {
      c.op = ScriptOp::kOverlay;
      GAIT_RETURN_IF_ERROR(arg_count(2, 2, "a name and on or off"));
      c.name = args[0];
      bool known = c.name == "all";
      for (const char* n : kOverlayNames) known = known || c.name == n;
      if (!known) {
        std::string names = "all";
        for (const char* n : kOverlayNames) names += std::string(", ") + n;
        return err("overlay: unknown name '" + c.name + "' (expected " + names + ")");
      }
      if (!to_on_off(args[1], &c.on)) return err("overlay: expected on or off, found '" + args[1] + "'");
    } else if (op == "facing") {
      c.op = ScriptOp::kFacing;
      if (args.empty() || (args[0] != "path" && args[0] != "fixed"))
        return err("facing: expected path or fixed <deg>");
      c.on = args[0] == "fixed";
      if (c.on) {
        GAIT_RETURN_IF_ERROR(arg_count(2, 2, "fixed and an angle in degrees"));
        GAIT_RETURN_IF_ERROR(number(1, &c.value, "an angle in degrees"));
        c.value *= kDegToRad;
      } else {
        GAIT_RETURN_IF_ERROR(arg_count(1, 1, "path alone"));
      }
    } else if (op == "face") {
      c.op = ScriptOp::kFace;
      c.on = !(args.size() == 1 && args[0] == "off");
      if (c.on) {
        GAIT_RETURN_IF_ERROR(arg_count(2, 2, "world x and z in metres, or off"));
        GAIT_RETURN_IF_ERROR(number(0, &c.a.x, "x"));
        GAIT_RETURN_IF_ERROR(number(1, &c.a.y, "z"));
        c.has_a = true;
      }
    } else if (op == "speed") {
      c.op = ScriptOp::kSpeed;
      GAIT_RETURN_IF_ERROR(arg_count(1, 1, "a speed in m/s"));
      GAIT_RETURN_IF_ERROR(number(0, &c.value, "a speed in m/s"));
      if (!(c.value > 0.0f)) return err("speed: the speed must be > 0 m/s, found " + args[0]);
    } else if (op == "screenshot") {
      c.op = ScriptOp::kScreenshot;
      GAIT_RETURN_IF_ERROR(arg_count(1, 1, "a file name"));
      c.name = args[0];
    } else if (op == "quit") {
      c.op = ScriptOp::kQuit;
      GAIT_RETURN_IF_ERROR(arg_count(0, 0, "nothing"));
    } else {
      return err("unknown command '" + op +
                 "' (expected click, shift-click, click-screen, shift-click-screen, camera, "
                 "follow, overlay, facing, face, speed, screenshot or quit)");
    }
    out.push_back(std::move(c));
  }
  return out;
}

Result<std::vector<ScriptCommand>> load_script(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Status{StatusCode::kNotFound, path + ": cannot open the script"};
  std::ostringstream s;
  s << f.rdbuf();
  return parse_script(s.str(), path);
}

}  // namespace gait::sample
