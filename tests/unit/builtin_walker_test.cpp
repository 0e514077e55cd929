#include <gtest/gtest.h>

#include "gait/offline/builtin_walker.h"

namespace gait {
namespace {

TEST(BuiltinWalker, Builds) {
  const Character c = make_builtin_walker();
  EXPECT_EQ(c.clip.frame_count, 37);
}

}  // namespace
}  // namespace gait
