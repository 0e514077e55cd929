// The path file of `gait follow`: what it accepts, and every refusal with its
// file, line and column.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gait/offline/path_eval.h"
#include "test_support.h"

namespace gait {
namespace {

std::string error_of(const std::string& text) {
  Result<PathSpec> r = parse_path_json(text, "p.json");
  EXPECT_FALSE(r.ok()) << text;
  if (r.ok()) return {};
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  return r.status().message();
}

TEST(PathJson, AcceptsTheDocumentedForm) {
  Result<PathSpec> r = parse_path_json(
      "{\n  \"waypoints\": [[0, 5], [5.5, -5]],\n  \"speed\": 0.8,\n  \"facing\": 1.5\n}\n",
      "p.json");
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  ASSERT_EQ(r->waypoints.size(), 2u);
  EXPECT_EQ(r->waypoints[1], Vec2(5.5f, -5.0f));
  EXPECT_FLOAT_EQ(r->speed, 0.8f);
  ASSERT_TRUE(r->facing.has_value());
  EXPECT_FLOAT_EQ(*r->facing, 1.5f);
  // Speed and facing are optional; facing may be null.
  r = parse_path_json(R"({"waypoints": [[1, 2]], "facing": null})", "p.json");
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_FLOAT_EQ(r->speed, 1.2f);
  EXPECT_FALSE(r->facing.has_value());
  // The limits themselves are accepted.
  EXPECT_TRUE(parse_path_json(R"({"waypoints": [[1, 2]], "speed": 0.05})", "p.json").ok());
  EXPECT_TRUE(parse_path_json(R"({"waypoints": [[1, 2]], "speed": 10})", "p.json").ok());
}

TEST(PathJson, UnknownKeysAreRefusedWhereTheyAre) {
  EXPECT_EQ(error_of("{\"waypoints\": [[0, 1]],\n \"sped\": 1.0}"),
            "p.json:2:2: unknown key \"sped\" (did you mean \"speed\"?); a path file has "
            "\"waypoints\", \"speed\" and \"facing\"");
  EXPECT_EQ(error_of(R"({"waypoints": [[0, 1]], "loop": true})"),
            "p.json:1:25: unknown key \"loop\"; a path file has \"waypoints\", \"speed\" and "
            "\"facing\"");
  EXPECT_EQ(error_of(R"({"waypoints": [[0, 1]], "speed": 1, "speed": 2})"),
            "p.json:1:37: the key \"speed\" is given twice");
}

TEST(PathJson, SyntaxErrorsGiveLineAndColumn) {
  EXPECT_EQ(error_of("{\"waypoints\": [[0, 1],\n  [2, 3],\n]}"),
            "p.json:3:1: not valid JSON: syntax error while parsing value - unexpected ']'; "
            "expected '[', '{', or a literal");
  EXPECT_EQ(error_of(""),
            "p.json:1:1: not valid JSON: syntax error while parsing value - unexpected end of "
            "input; expected '[', '{', or a literal");
}

TEST(PathJson, WaypointErrorsPointAtTheWaypoint) {
  EXPECT_EQ(error_of("{\"waypoints\": [\n  [0, 1],\n  [2, \"x\"]\n]}"),
            "p.json:3:3: waypoints[1]: expected [x, z] (two numbers, metres)");
  EXPECT_EQ(error_of(R"({"waypoints": [[0, 1], 5]})"),
            "p.json:1:24: waypoints[1]: expected [x, z] (two numbers, metres)");
  EXPECT_EQ(error_of(R"({"waypoints": [[0, 1e300]]})"),
            "p.json:1:16: waypoints[0]: expected a position within 1000 km of the origin");
  EXPECT_EQ(error_of(R"({"waypoints": []})"),
            "p.json:1:2: \"waypoints\" is empty; give at least one");
  EXPECT_EQ(error_of(R"({"speed": 1})"),
            "p.json:1:1: no \"waypoints\"; expected \"waypoints\": [[x, z], ...]");
  EXPECT_EQ(error_of("[[0, 1]]"),
            "p.json:1:1: expected an object {\"waypoints\": [[x, z], ...], \"speed\": m/s, "
            "\"facing\": null | radians}");
}

TEST(PathJson, ASpeedThatCannotMoveTheCharacterIsRefused) {
  EXPECT_EQ(error_of("{\"waypoints\": [[0, 1]],\n  \"speed\": 1e-30}"),
            "p.json:2:3: \"speed\": expected a speed in metres per second from 0.05 to 10, got "
            "1e-30 (slower than that a character stands still and never arrives)");
  EXPECT_EQ(error_of(R"({"waypoints": [[0, 1]], "speed": 0})"),
            "p.json:1:25: \"speed\": expected a speed in metres per second from 0.05 to 10, got 0");
  EXPECT_EQ(error_of(R"({"waypoints": [[0, 1]], "speed": 11})"),
            "p.json:1:25: \"speed\": expected a speed in metres per second from 0.05 to 10, got "
            "11");
  EXPECT_EQ(error_of(R"({"waypoints": [[0, 1]], "speed": "fast"})"),
            "p.json:1:25: \"speed\": expected a speed in metres per second from 0.05 to 10, got "
            "\"fast\"");
  EXPECT_EQ(error_of(R"({"waypoints": [[0, 1]], "facing": "north"})"),
            "p.json:1:25: \"facing\": expected null or an angle in radians");
}

TEST(PathJson, FilesThatCannotBeReadAreNamed) {
  Result<PathSpec> r = load_path_json("/nonexistent/dir/path.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(r.status().message(), "/nonexistent/dir/path.json: no such file");
  r = load_path_json("/");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIoError);
  EXPECT_EQ(r.status().message(), "/: not a regular file; expected a path JSON file");
}

}  // namespace
}  // namespace gait
