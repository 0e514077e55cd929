// libFuzzer harness: parse_path_json() on arbitrary text, the path file of
// `gait follow` (gait/offline/path_eval.h).
//
// Oracle: never a crash, hang, sanitizer report or exception; an error is a
// kParseError whose message starts with "fuzz.json:<line>:<column>: " at a
// position inside the text (line and column count from 1, the column in
// bytes); a success has at least one finite waypoint within 1000 km, a
// speed in [kMinPathSpeed, kMaxPathSpeed] and a finite facing if any.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.h"
#include "gait/offline/path_eval.h"

namespace {

// "fuzz.json:L:C: ..." with L and C inside the text.
void check_position(const std::string& message, const std::string& text) {
  const std::string prefix = "fuzz.json:";
  gait::fuzz::require(message.compare(0, prefix.size(), prefix) == 0,
                      "message does not start with the source", message);
  size_t at = prefix.size();
  auto number = [&](char end) {
    size_t v = 0, digits = 0;
    while (at < message.size() && message[at] >= '0' && message[at] <= '9' && digits < 12) {
      v = v * 10 + static_cast<size_t>(message[at] - '0');
      ++at;
      ++digits;
    }
    gait::fuzz::require(digits > 0 && at < message.size() && message[at] == end,
                        "message has no line:column", message);
    ++at;
    return v;
  };
  const size_t line = number(':');
  const size_t column = number(':');
  // The reported line exists, and the column is at most one past its end.
  size_t l = 1, length = 0;
  for (char c : text) {
    if (l == line && c == '\n') break;
    if (c == '\n') ++l;
    else if (l == line) ++length;
  }
  gait::fuzz::require(line >= 1 && l == line, "line outside the text", message);
  gait::fuzz::require(column >= 1 && column <= length + 1, "column outside the line", message);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const gait::Result<gait::PathSpec> r = gait::parse_path_json(text, "fuzz.json");
  if (!r.ok()) {
    gait::fuzz::check_error(r.status(), "fuzz.json", {gait::StatusCode::kParseError});
    check_position(r.status().message(), text);
    return 0;
  }
  const gait::PathSpec& p = *r;
  gait::fuzz::require(!p.waypoints.empty(), "accepted a path without waypoints");
  for (const gait::Vec2& w : p.waypoints)
    gait::fuzz::require(std::isfinite(w.x) && std::isfinite(w.y) && std::abs(w.x) <= 1e6f &&
                            std::abs(w.y) <= 1e6f,
                        "accepted a waypoint that is not finite or beyond 1000 km");
  gait::fuzz::require(p.speed >= gait::kMinPathSpeed && p.speed <= gait::kMaxPathSpeed,
                      "accepted a speed out of range", std::to_string(p.speed));
  if (p.facing) gait::fuzz::require(std::isfinite(*p.facing), "accepted a non-finite facing");
  return 0;
}
