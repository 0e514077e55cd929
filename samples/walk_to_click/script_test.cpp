// Click-script parsing of the walk_to_click sample: every command, and each
// malformed line refused with its line number.
#include <gtest/gtest.h>

#include "script.h"

namespace gait::sample {
namespace {

std::vector<ScriptCommand> parse_ok(const std::string& text) {
  Result<std::vector<ScriptCommand>> r = parse_script(text, "t.script");
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  return r.ok() ? r.value() : std::vector<ScriptCommand>{};
}

std::string parse_error(const std::string& text) {
  Result<std::vector<ScriptCommand>> r = parse_script(text, "t.script");
  EXPECT_FALSE(r.ok());
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  return r.status().message();
}

TEST(WalkToClickScript, ParsesEveryCommand) {
  const auto c = parse_ok(
      "# a comment\n"
      "\n"
      "0.5 click 2 -3.5   # trailing comment\n"
      "1 shift-click 4 0\n"
      "1.5 click-screen 640 360\n"
      "2 shift-click-screen 700 400\n"
      "2 camera 30 45 8\n"
      "2 camera 30 45 8 1 2\n"
      "3 follow on\n"
      "3 overlay capsules on\n"
      "3 overlay all off\n"
      "4 facing fixed 90\n"
      "4 facing path\n"
      "5 speed 1.5\n"
      "6 screenshot out/a.png\n"
      "7 quit\n");
  ASSERT_EQ(c.size(), 14u);
  EXPECT_EQ(c[0].op, ScriptOp::kClick);
  EXPECT_FLOAT_EQ(c[0].time, 0.5f);
  EXPECT_FLOAT_EQ(c[0].a.x, 2.0f);
  EXPECT_FLOAT_EQ(c[0].a.y, -3.5f);
  EXPECT_EQ(c[0].line, 3);
  EXPECT_EQ(c[1].op, ScriptOp::kShiftClick);
  EXPECT_EQ(c[2].op, ScriptOp::kClickScreen);
  EXPECT_FLOAT_EQ(c[2].a.y, 360.0f);
  EXPECT_EQ(c[3].op, ScriptOp::kShiftClickScreen);
  EXPECT_EQ(c[4].op, ScriptOp::kCamera);
  EXPECT_NEAR(c[4].yaw, 30.0f * kPi / 180.0f, 1e-6f);
  EXPECT_NEAR(c[4].pitch, 45.0f * kPi / 180.0f, 1e-6f);
  EXPECT_FLOAT_EQ(c[4].distance, 8.0f);
  EXPECT_FALSE(c[4].has_a);
  EXPECT_TRUE(c[5].has_a);
  EXPECT_FLOAT_EQ(c[5].a.y, 2.0f);
  EXPECT_EQ(c[6].op, ScriptOp::kFollow);
  EXPECT_TRUE(c[6].on);
  EXPECT_EQ(c[7].name, "capsules");
  EXPECT_TRUE(c[7].on);
  EXPECT_EQ(c[8].name, "all");
  EXPECT_FALSE(c[8].on);
  EXPECT_TRUE(c[9].on);
  EXPECT_NEAR(c[9].value, kPi / 2.0f, 1e-6f);
  EXPECT_FALSE(c[10].on);
  EXPECT_FLOAT_EQ(c[11].value, 1.5f);
  EXPECT_EQ(c[12].name, "out/a.png");
  EXPECT_EQ(c[13].op, ScriptOp::kQuit);
}

TEST(WalkToClickScript, EmptyScriptIsEmpty) { EXPECT_TRUE(parse_ok("# nothing\n\n").empty()); }

TEST(WalkToClickScript, RefusesAMissingTime) {
  EXPECT_NE(parse_error("click 1 2\n").find("t.script:1: expected a time"), std::string::npos);
}

TEST(WalkToClickScript, RefusesANegativeTime) {
  EXPECT_NE(parse_error("-1 click 1 2\n").find(":1:"), std::string::npos);
}

TEST(WalkToClickScript, RefusesDecreasingTimes) {
  EXPECT_NE(parse_error("2 click 1 2\n1 click 0 0\n").find("t.script:2: times must not decrease"),
            std::string::npos);
}

TEST(WalkToClickScript, RefusesATimeWithoutACommand) {
  EXPECT_NE(parse_error("1\n").find("expected a command"), std::string::npos);
}

TEST(WalkToClickScript, RefusesAnUnknownCommand) {
  EXPECT_NE(parse_error("1 jump 2 3\n").find("unknown command 'jump'"), std::string::npos);
}

TEST(WalkToClickScript, RefusesAClickWithOneNumber) {
  EXPECT_NE(parse_error("1 click 2\n").find("click: expected world x and z"), std::string::npos);
}

TEST(WalkToClickScript, RefusesAClickWithExtraWords) {
  EXPECT_NE(parse_error("1 click 2 3 4\n").find("found 3 argument"), std::string::npos);
}

TEST(WalkToClickScript, RefusesANonNumericCoordinate) {
  EXPECT_NE(parse_error("1 shift-click 2 abc\n").find("found 'abc'"), std::string::npos);
}

TEST(WalkToClickScript, RefusesANonFiniteCoordinate) {
  EXPECT_NE(parse_error("1 click-screen nan 3\n").find("pixel x"), std::string::npos);
}

TEST(WalkToClickScript, RefusesACameraWithFourNumbers) {
  EXPECT_NE(parse_error("1 camera 1 2 3 4\n").find("camera: expected yaw"), std::string::npos);
}

TEST(WalkToClickScript, RefusesACameraAtZeroDistance) {
  EXPECT_NE(parse_error("1 camera 0 30 0\n").find("distance must be > 0"), std::string::npos);
}

TEST(WalkToClickScript, RefusesAnUnknownOverlay) {
  EXPECT_NE(parse_error("1 overlay sparkles on\n").find("unknown name 'sparkles'"),
            std::string::npos);
}

TEST(WalkToClickScript, RefusesAnOverlayWithoutOnOff) {
  EXPECT_NE(parse_error("1 overlay path maybe\n").find("expected on or off"), std::string::npos);
}

TEST(WalkToClickScript, RefusesFollowWithoutOnOff) {
  EXPECT_NE(parse_error("1 follow yes\n").find("follow: expected on or off"), std::string::npos);
}

TEST(WalkToClickScript, RefusesAFixedFacingWithoutAnAngle) {
  EXPECT_NE(parse_error("1 facing fixed\n").find("facing"), std::string::npos);
}

TEST(WalkToClickScript, RefusesAnUnknownFacingMode) {
  EXPECT_NE(parse_error("1 facing sideways\n").find("expected path or fixed"), std::string::npos);
}

TEST(WalkToClickScript, FacesAPointAndStops) {
  const auto c = parse_ok("1 face 4 -2\n2 face off\n");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].op, ScriptOp::kFace);
  EXPECT_TRUE(c[0].on);
  EXPECT_TRUE(c[0].has_a);
  EXPECT_FLOAT_EQ(c[0].a.x, 4.0f);
  EXPECT_FLOAT_EQ(c[0].a.y, -2.0f);
  EXPECT_EQ(c[1].op, ScriptOp::kFace);
  EXPECT_FALSE(c[1].on);
}

TEST(WalkToClickScript, RefusesAFaceWithoutAPoint) {
  EXPECT_NE(parse_error("1 face 4\n").find("face: expected world x and z"), std::string::npos);
  EXPECT_NE(parse_error("1 face\n").find("face: expected world x and z"), std::string::npos);
  EXPECT_NE(parse_error("1 face a b\n").find("face: expected x as a number"), std::string::npos);
}

TEST(WalkToClickScript, RefusesAZeroSpeed) {
  EXPECT_NE(parse_error("1 speed 0\n").find("must be > 0"), std::string::npos);
}

TEST(WalkToClickScript, RefusesAScreenshotWithoutAFile) {
  EXPECT_NE(parse_error("1 screenshot\n").find("expected a file name"), std::string::npos);
}

TEST(WalkToClickScript, RefusesQuitWithArguments) {
  EXPECT_NE(parse_error("1 quit now\n").find("quit: expected nothing"), std::string::npos);
}

TEST(WalkToClickScript, MissingFileIsNotFound) {
  Result<std::vector<ScriptCommand>> r = load_script("/nonexistent/walk.script");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
}

TEST(WalkToClickScript, PlayerHandsOutCommandsWhenDue) {
  ScriptPlayer p(parse_ok("0 click 1 1\n1 click 2 2\n1 quit\n"));
  ASSERT_TRUE(p.next_due(0.0f).has_value());
  EXPECT_FALSE(p.next_due(0.5f).has_value());
  const auto a = p.next_due(1.0f);
  ASSERT_TRUE(a.has_value());
  EXPECT_FLOAT_EQ(a->a.x, 2.0f);
  ASSERT_TRUE(p.next_due(1.0f).has_value());
  EXPECT_TRUE(p.finished());
  EXPECT_FALSE(p.next_due(100.0f).has_value());
}

}  // namespace
}  // namespace gait::sample
