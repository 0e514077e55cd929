// BVH values that parse but no capture holds are refused at import, with the
// file, line, joint and channel (a root channel of 1e38 used to pass import
// and break the bake without saying where).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gait/offline/bvh_importer.h"

namespace gait {
namespace {

// tests/unit/bvh_importer_test.cpp's base file; line numbers are its own.
std::vector<std::string> base() {
  return {"HIERARCHY",
          "ROOT Hips",
          "{",
          "  OFFSET 0 0 0",
          "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
          "  JOINT Leg",
          "  {",
          "    OFFSET 0 -1 0",
          "    CHANNELS 3 Zrotation Xrotation Yrotation",
          "    End Site",
          "    {",
          "      OFFSET 0 -1 0",
          "    }",
          "  }",
          "}",
          "MOTION",
          "Frames: 2",
          "Frame Time: 0.1",
          "0 1 0 0 0 0 0 0 0",
          "0 1 0 0 0 0 10 0 0"};
}

std::string with_line(int line, const std::string& text, BvhImportOptions* options = nullptr) {
  std::vector<std::string> ls = base();
  ls[line - 1] = text;
  std::string s;
  for (const std::string& l : ls) s += l + "\n";
  (void)options;
  return s;
}

Status parse(const std::string& text, float scale = 1.0f) {
  BvhImportOptions o;
  o.scale = scale;
  Result<Character> r = parse_bvh(text, "test.bvh", o);
  return r.ok() ? Status::Ok() : r.status();
}

TEST(BvhValues, AbsurdPositionsAreRefusedWithFileLineAndJoint) {
  Status s = parse(with_line(19, "0 1e38 0 0 0 0 0 0 0"));
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_EQ(s.message(),
            "test.bvh:19: joint 'Hips' Yposition is 1e+38: 1e+38 m at 1 m per file unit; Gait "
            "takes positions within 10 km");
  // The second frame, at a centimetre scale: 2e6 cm is 20 km.
  s = parse(with_line(20, "2e6 1 0 0 0 0 10 0 0"), 0.01f);
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_EQ(s.message(),
            "test.bvh:20: joint 'Hips' Xposition is 2e+06: 20000 m at 0.01 m per file unit; Gait "
            "takes positions within 10 km");
  // An OFFSET is named with the joint's line.
  s = parse(with_line(8, "    OFFSET 0 -1e30 0"));
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_EQ(s.message(),
            "test.bvh:6: joint 'Leg' OFFSET y is -1e+30: -1e+30 m at 1 m per file unit; Gait "
            "takes offsets within 10 km");
}

TEST(BvhValues, AbsurdAnglesAreRefused) {
  const Status s = parse(with_line(20, "0 1 0 0 0 0 1e9 0 0"));
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_EQ(s.message(),
            "test.bvh:20: joint 'Leg' Zrotation is 1e+09: Gait takes angles within 1e+06 degrees");
}

TEST(BvhValues, LargeButRealValuesPass) {
  // Millimetres (a 9 km walk) and angles wound up over many turns.
  EXPECT_TRUE(parse(with_line(20, "9e6 1000 0 0 0 0 7200 0 0"), 0.001f).ok());
  EXPECT_TRUE(parse(with_line(19, "0 1 0 -36000 0 0 0 0 0")).ok());
}

TEST(BvhValues, AMissingFileSaysNoSuchFileAsTheCommandLineDoes) {
  Result<Character> r = import_bvh("/nonexistent/dir/walk.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(r.status().message(), "/nonexistent/dir/walk.bvh: no such file");
}

}  // namespace
}  // namespace gait
