// Controller::tick()'s fast paths (docs/performance.md): the fused sampling +
// FK pass, joints sampled once, the leg chains refreshed after IK, and the
// reuse of the last ParamIndex answer must all give what the plain
// computation gives.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "gait/core/fk.h"
#include "gait/offline/bake.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"
#include "gait/runtime/controller.h"
#include "walker_fixture.h"

namespace gait {
namespace {

enum class Extras {
  kNone,      // the built-in walker as it is
  kConstant,  // plus a chain of joints that hold their rest pose in every frame
  kScaled,    // plus a chain of joints that sway and scale (no unit-scale path)
};

void PrintTo(Extras e, std::ostream* os) {
  *os << (e == Extras::kNone ? "walker" : e == Extras::kConstant ? "constant extras" : "scaled extras");
}

// The built-in walker, optionally with a chain of 9 extra joints under the
// head, baked on a small box (a few hundred samples, well under a second).
std::shared_ptr<const ParamIndex> walker_index(Extras extras) {
  Character ch = builtin_character();
  if (extras != Extras::kNone) {
    const int base = ch.skeleton.joint_count();
    const int head = std::max(0, ch.skeleton.find("Head"));
    constexpr int kExtra = 9;
    for (int k = base; k < base + kExtra; ++k) {
      ch.skeleton.names.push_back("Extra" + std::to_string(k));
      ch.skeleton.parents.push_back(k == base ? head : k - 1);
      Transform t;
      t.translation = Vec3(0.0f, 0.02f, 0.01f);
      ch.skeleton.rest.push_back(t);
    }
    Clip c = ch.clip;
    c.joint_count = base + kExtra;
    c.locals.clear();
    for (int f = 0; f < ch.clip.frame_count; ++f) {
      const auto fr = ch.clip.frame(f);
      c.locals.insert(c.locals.end(), fr.begin(), fr.end());
      for (int k = base; k < base + kExtra; ++k) {
        Transform t = ch.skeleton.rest[k];
        if (extras == Extras::kScaled) {
          const float a = 6.2831853f * f / ch.clip.frame_count + 0.5f * k;
          t.rotation = glm::angleAxis(0.2f * std::sin(a), glm::normalize(Vec3(1, 0.3f, 0)));
          t.scale = Vec3(1.0f + 0.05f * std::sin(a));
        }
        c.locals.push_back(t);
      }
    }
    ch.clip = c;
  }
  Result<CycleAnalysis> a = test::analysis_of(ch);
  if (!a.ok()) return nullptr;
  std::shared_ptr<const MotionAsset> asset = test::small_bake(a->cycle);
  if (!asset) return nullptr;
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(asset);
  return index.ok() ? *index : nullptr;
}

// A command that walks, turns both ways, faces off the travel, stops and
// starts again, with the odd long tick (substeps).
struct Command {
  float dt;
  Vec2 velocity;
  float heading;
};
Command command(int i) {
  const float t = i / 60.0f;
  const int phase = (i / 120) % 5;
  const float speed = phase == 3 ? 0.0f : 0.5f + 0.3f * phase;
  const float dir = 0.8f * std::sin(0.7f * t) + (phase == 4 ? 1.5f : 0.0f);
  const float facing = phase == 2 ? 0.5f : 0.0f;
  return {i % 50 == 49 ? 0.1f : 1.0f / 60.0f, speed * Vec2(std::sin(dir), std::cos(dir)),
          dir + facing};
}

bool same_bits(std::span<const Transform> a, std::span<const Transform> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

class ControllerPose : public ::testing::TestWithParam<Extras> {};

// model_pose() is FK of local_pose() (to float rounding: the pelvis drop is
// applied to both after FK), whichever path computed them.
TEST_P(ControllerPose, ModelPoseIsForwardKinematicsOfLocalPose) {
  const std::shared_ptr<const ParamIndex> index = walker_index(GetParam());
  ASSERT_NE(index, nullptr);
  auto c = std::move(Controller::create(index).value());
  const Skeleton& skeleton = index->asset().cycle().skeleton;
  std::vector<Transform> fk(static_cast<size_t>(c->joint_count()));
  for (int i = 0; i < 900; ++i) {
    const Command cmd = command(i);
    ASSERT_TRUE(c->tick(cmd.dt, cmd.velocity, cmd.heading).ok());
    ASSERT_TRUE(local_to_model(skeleton, c->local_pose(), fk).ok());
    const auto model = c->model_pose();
    for (size_t k = 0; k < fk.size(); ++k) {
      ASSERT_LT(glm::length(model[k].translation - fk[k].translation), 1e-5f)
          << "tick " << i << ", joint " << skeleton.names[k];
      ASSERT_GT(std::abs(glm::dot(model[k].rotation, fk[k].rotation)), 1.0f - 1e-6f)
          << "tick " << i << ", joint " << skeleton.names[k];
      ASSERT_LT(glm::length(model[k].scale - fk[k].scale), 1e-5f)
          << "tick " << i << ", joint " << skeleton.names[k];
    }
  }
}

// The controller reuses its last ParamIndex answer while it provably stays
// the same. A controller whose answers were cached along another walk must
// then, after reset(), walk bit for bit like a fresh one.
TEST_P(ControllerPose, AnswersDoNotDependOnWhatWasAskedBefore) {
  const std::shared_ptr<const ParamIndex> index = walker_index(GetParam());
  ASSERT_NE(index, nullptr);
  auto fresh = std::move(Controller::create(index).value());
  auto used = std::move(Controller::create(index).value());
  for (int i = 0; i < 600; ++i) {  // another walk, slightly off the one below
    const Command cmd = command(i + 37);
    ASSERT_TRUE(used->tick(cmd.dt, 1.02f * cmd.velocity, cmd.heading + 0.01f).ok());
  }
  used->reset();
  for (int i = 0; i < 900; ++i) {
    const Command cmd = command(i);
    ASSERT_TRUE(fresh->tick(cmd.dt, cmd.velocity, cmd.heading).ok());
    ASSERT_TRUE(used->tick(cmd.dt, cmd.velocity, cmd.heading).ok());
    ASSERT_TRUE(same_bits(fresh->local_pose(), used->local_pose())) << "tick " << i;
    ASSERT_TRUE(same_bits(fresh->model_pose(), used->model_pose())) << "tick " << i;
    const DeformParams& a = fresh->params();
    const DeformParams& b = used->params();
    ASSERT_TRUE(a.turn == b.turn && a.stride == b.stride && a.facing == b.facing &&
                a.cadence == b.cadence)
        << "tick " << i;
    ASSERT_EQ(fresh->quality(), used->quality()) << "tick " << i;
    for (Side s : {Side::kLeft, Side::kRight}) {
      ASSERT_EQ(fresh->foot(s).ankle_position, used->foot(s).ankle_position) << "tick " << i;
      ASSERT_EQ(fresh->foot(s).locked, used->foot(s).locked) << "tick " << i;
    }
  }
}

// A joint that the clip never moves keeps exactly the local the clip gives it.
TEST(ControllerPoseConstant, JointsTheClipNeverMovesKeepTheirLocal) {
  const std::shared_ptr<const ParamIndex> index = walker_index(Extras::kConstant);
  ASSERT_NE(index, nullptr);
  const Cycle& cycle = index->asset().cycle();
  const int first = cycle.skeleton.find("Extra" + std::to_string(cycle.joint_count() - 9));
  ASSERT_GE(first, 0);
  auto c = std::move(Controller::create(index).value());
  for (int i = 0; i < 300; ++i) {
    const Command cmd = command(i);
    ASSERT_TRUE(c->tick(cmd.dt, cmd.velocity, cmd.heading).ok());
    for (int k = first; k < cycle.joint_count(); ++k) {
      const Transform want = lerp(cycle.frame(0)[k], cycle.frame(1)[k], 0.5f);
      const Transform& got = c->local_pose()[k];
      ASSERT_EQ(got.translation, want.translation) << "tick " << i << ", joint " << k;
      ASSERT_EQ(got.rotation, want.rotation) << "tick " << i << ", joint " << k;
      ASSERT_EQ(got.scale, want.scale) << "tick " << i << ", joint " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Rigs, ControllerPose,
                         ::testing::Values(Extras::kNone, Extras::kConstant, Extras::kScaled),
                         [](const ::testing::TestParamInfo<Extras>& info) {
                           switch (info.param) {
                             case Extras::kNone: return std::string("Walker");
                             case Extras::kConstant: return std::string("ConstantExtras");
                             case Extras::kScaled: return std::string("ScaledExtras");
                           }
                           return std::string("Unknown");
                         });

}  // namespace
}  // namespace gait
