// validate(ParamBox): every limit of a box, refused in turn with the field
// named, the same answer for a bake, a C bake desc and MotionAsset::create.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "gait/runtime/motion_asset.h"

namespace gait {
namespace {

void expect_refused(const ParamBox& b, StatusCode code, const std::string& names) {
  const Status s = validate(b);
  EXPECT_EQ(s.code(), code) << s.to_string();
  EXPECT_NE(s.message().find(names), std::string::npos) << s.message();
}

TEST(ParamBoxValidate, TheDefaultBoxAndAPointAreFine) {
  EXPECT_TRUE(validate(ParamBox{}).ok());
  ParamBox point;
  point.turn = point.stride = point.facing = {0.0f, 0.0f, 1};
  point.cadence = {1.0f, 1.0f, 1};
  point.refine_levels = 0;
  EXPECT_TRUE(validate(point).ok());
}

TEST(ParamBoxValidate, EachAxisLimit) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  ParamAxis ParamBox::*axes[4] = {&ParamBox::turn, &ParamBox::stride, &ParamBox::facing,
                                  &ParamBox::cadence};
  const char* names[4] = {"box.turn", "box.stride", "box.facing", "box.cadence"};
  for (int a = 0; a < 4; ++a) {
    for (const ParamAxis bad : {ParamAxis{1.0f, 0.5f, 3}, ParamAxis{0.5f, nan, 3},
                                ParamAxis{-inf, 1.0f, 3}, ParamAxis{0.5f, 1.0f, 0},
                                ParamAxis{0.5f, 1.0f, -4}, ParamAxis{0.5f, 1.0f, 100001}}) {
      ParamBox b;
      b.*axes[a] = bad;
      expect_refused(b, StatusCode::kInvalidArgument, names[a]);
    }
  }
}

TEST(ParamBoxValidate, CadenceMustBePositive) {
  ParamBox b;
  b.cadence = {0.0f, 1.5f, 4};
  expect_refused(b, StatusCode::kInvalidArgument, "box.cadence.min must be > 0");
}

TEST(ParamBoxValidate, RefineLevels) {
  for (int levels : {-1, 9}) {
    ParamBox b;
    b.refine_levels = levels;
    expect_refused(b, StatusCode::kOutOfRange, "box.refine_levels must be 0..8, got " +
                                                    std::to_string(levels));
  }
}

}  // namespace
}  // namespace gait
