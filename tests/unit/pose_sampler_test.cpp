// PoseSamplingJob and LegWriteJob: the pose equals the plain computation
// (lerp of the two frames, then FK; locals written back from model
// rotations), joints the cycle never moves are filled once, and every
// invalid input is refused in turn before anything is written.
#include "gait/runtime/pose_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "gait/core/fk.h"
#include "gait/runtime/motion_asset.h"
#include "walker_fixture.h"

namespace gait {
namespace {

std::shared_ptr<const MotionAsset> walker_asset() {
  Result<CycleAnalysis> a = test::walker_analysis();
  if (!a.ok()) return nullptr;
  Result<std::shared_ptr<const MotionAsset>> asset = MotionAsset::prepare(a->cycle, {});
  return asset.ok() ? *asset : nullptr;
}

struct Buffers {
  std::vector<Transform> local, model;
  std::vector<float> scratch;
  explicit Buffers(int joints)
      : local(static_cast<size_t>(joints)),
        model(static_cast<size_t>(joints)),
        scratch(pose_scratch_floats(joints)) {}
};

PoseSamplingJob sampling_job(const MotionAsset& asset, const PoseLayout& layout, float frame,
                             Buffers& b) {
  PoseSamplingJob job;
  job.asset = &asset;
  job.layout = &layout;
  job.frame = frame;
  job.local = b.local;
  job.model = b.model;
  job.scratch = b.scratch;
  return job;
}

void expect_near(const Transform& a, const Transform& b, float tol) {
  EXPECT_NEAR(glm::length(a.translation - b.translation), 0.0f, tol);
  EXPECT_NEAR(std::abs(glm::dot(a.rotation, b.rotation)), 1.0f, tol);
}

TEST(PoseSamplingJob, IsTheLerpOfTwoFramesThenForwardKinematics) {
  const auto asset = walker_asset();
  ASSERT_TRUE(asset);
  const Cycle& c = asset->cycle();
  const PoseLayout layout(*asset);
  EXPECT_TRUE(layout.unit_scale());
  Buffers b(c.joint_count());
  layout.fill_constant_locals(*asset, b.local);
  for (float frame : {0.0f, 3.25f, 17.5f, static_cast<float>(c.frame_count) - 0.01f}) {
    ASSERT_TRUE(sampling_job(*asset, layout, frame, b).run().ok());
    const int i0 = static_cast<int>(frame);
    const int i1 = (i0 + 1) % c.frame_count;
    std::vector<Transform> want_local(c.joint_count()), want_model(c.joint_count());
    for (int k = 0; k < c.joint_count(); ++k)
      want_local[k] = lerp(c.frame(i0)[k], c.frame(i1)[k], frame - i0);
    ASSERT_TRUE(local_to_model(c.skeleton, want_local, want_model).ok());
    for (int k = 0; k < c.joint_count(); ++k) {
      expect_near(b.local[k], want_local[k], 1e-6f);
      expect_near(b.model[k], want_model[k], 1e-5f);
    }
  }
}

TEST(PoseSamplingJob, AnswersDoNotDependOnTheFrameBefore) {
  const auto asset = walker_asset();
  ASSERT_TRUE(asset);
  const PoseLayout layout(*asset);
  const int j = asset->cycle().joint_count();
  Buffers a(j), b(j);
  layout.fill_constant_locals(*asset, a.local);
  layout.fill_constant_locals(*asset, b.local);
  ASSERT_TRUE(sampling_job(*asset, layout, 30.0f, a).run().ok());
  ASSERT_TRUE(sampling_job(*asset, layout, 5.5f, a).run().ok());
  ASSERT_TRUE(sampling_job(*asset, layout, 5.5f, b).run().ok());
  EXPECT_EQ(std::memcmp(a.local.data(), b.local.data(), j * sizeof(Transform)), 0);
  EXPECT_EQ(std::memcmp(a.model.data(), b.model.data(), j * sizeof(Transform)), 0);
}

TEST(PoseSamplingJob, RefusesEachInvalidInputAndWritesNothing) {
  const auto asset = walker_asset();
  ASSERT_TRUE(asset);
  const PoseLayout layout(*asset);
  const int j = asset->cycle().joint_count();
  Buffers b(j);
  const std::vector<Transform> untouched = b.model;
  auto refused = [&](PoseSamplingJob job) {
    EXPECT_EQ(job.validate().code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(job.run().code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(std::memcmp(b.model.data(), untouched.data(), j * sizeof(Transform)), 0);
  };
  PoseSamplingJob job = sampling_job(*asset, layout, 1.0f, b);
  ASSERT_TRUE(job.validate().ok());
  {
    PoseSamplingJob x = job;
    x.asset = nullptr;
    refused(x);
  }
  {
    PoseSamplingJob x = job;
    x.layout = nullptr;
    refused(x);
  }
  {
    PoseSamplingJob x = job;
    x.local = std::span<Transform>(b.local).first(static_cast<size_t>(j - 1));
    refused(x);
  }
  {
    PoseSamplingJob x = job;
    x.model = {};
    refused(x);
  }
  {
    PoseSamplingJob x = job;
    x.scratch = std::span<float>(b.scratch).first(b.scratch.size() - 1);
    refused(x);
  }
  for (float bad : {-0.5f, static_cast<float>(asset->cycle().frame_count) + 0.5f,
                    std::numeric_limits<float>::quiet_NaN(),
                    std::numeric_limits<float>::infinity()}) {
    PoseSamplingJob x = job;
    x.frame = bad;
    refused(x);
  }
}

TEST(PoseLayout, OfAnotherSkeletonIsRefused) {
  const auto asset = walker_asset();
  ASSERT_TRUE(asset);
  // A layout made from a cycle with one more joint.
  Cycle bigger = asset->cycle();
  bigger.skeleton.names.push_back("extra");
  bigger.skeleton.parents.push_back(0);
  bigger.skeleton.rest.push_back(Transform{});
  std::vector<Transform> locals;
  for (int f = 0; f < bigger.frame_count; ++f) {
    const auto fr = asset->cycle().frame(f);
    locals.insert(locals.end(), fr.begin(), fr.end());
    locals.push_back(Transform{});
  }
  bigger.locals = locals;
  Result<std::shared_ptr<const MotionAsset>> other = MotionAsset::prepare(bigger, {});
  ASSERT_TRUE(other.ok()) << other.status().to_string();
  const PoseLayout wrong(**other);
  EXPECT_EQ(wrong.joint_count(), asset->cycle().joint_count() + 1);
  EXPECT_FALSE(wrong.animated(wrong.joint_count() - 1));  // it never moves
  Buffers b(wrong.joint_count());
  PoseSamplingJob job = sampling_job(*asset, wrong, 1.0f, b);
  EXPECT_EQ(job.run().code(), StatusCode::kInvalidArgument);
  LegWriteJob write;
  write.asset = asset.get();
  write.layout = &wrong;
  EXPECT_EQ(write.validate().code(), StatusCode::kInvalidArgument);
}

TEST(LegWriteJob, WritesTheSolvedModelRotationsAsLocals) {
  const auto asset = walker_asset();
  ASSERT_TRUE(asset);
  const Cycle& c = asset->cycle();
  const PoseLayout layout(*asset);
  Buffers b(c.joint_count());
  layout.fill_constant_locals(*asset, b.local);
  ASSERT_TRUE(sampling_job(*asset, layout, 8.5f, b).run().ok());
  const std::vector<Transform> sampled = b.model;
  // Bend each knee by 0.3 rad more, in model space, and lower the body 2 cm.
  LegSolve legs[kSideCount];
  for (int s = 0; s < kSideCount; ++s) {
    const LegJoints& l = c.legs.legs[s];
    legs[s].upper_rotation = b.model[l.upper].rotation;
    legs[s].lower_rotation =
        glm::angleAxis(0.3f, Vec3(1.0f, 0.0f, 0.0f)) * b.model[l.lower].rotation;
    legs[s].foot_rotation = b.model[l.foot].rotation;
  }
  LegWriteJob write;
  write.asset = asset.get();
  write.layout = &layout;
  write.legs = legs;
  write.pelvis_drop = 0.02f;
  write.local = b.local;
  write.model = b.model;
  write.scratch = b.scratch;
  ASSERT_TRUE(write.run().ok());
  std::vector<Transform> fk(c.joint_count());
  ASSERT_TRUE(local_to_model(c.skeleton, b.local, fk).ok());
  for (int k = 0; k < c.joint_count(); ++k) {
    expect_near(b.model[k], fk[k], 1e-5f);  // the model pose is FK of the locals
    // Every joint off the legs came down by the drop and kept its rotation.
    bool on_leg = false;
    for (int s = 0; s < kSideCount; ++s)
      for (int x : asset->leg_chain(static_cast<Side>(s))) on_leg |= x == k;
    if (on_leg) continue;
    EXPECT_NEAR(b.model[k].translation.y, sampled[k].translation.y - 0.02f, 1e-6f);
    EXPECT_EQ(b.model[k].rotation, sampled[k].rotation);
  }
  for (int s = 0; s < kSideCount; ++s) {
    const LegJoints& l = c.legs.legs[s];
    EXPECT_NEAR(std::abs(glm::dot(b.model[l.lower].rotation, legs[s].lower_rotation)), 1.0f,
                1e-6f);
    EXPECT_NEAR(std::abs(glm::dot(b.model[l.foot].rotation, legs[s].foot_rotation)), 1.0f,
                1e-6f);
    EXPECT_NEAR(b.model[l.upper].translation.y, sampled[l.upper].translation.y - 0.02f, 1e-6f);
  }
  EXPECT_NEAR(b.model[c.legs.hips].translation.y, sampled[c.legs.hips].translation.y - 0.02f,
              1e-6f);
}

TEST(LegWriteJob, RefusesEachInvalidInput) {
  const auto asset = walker_asset();
  ASSERT_TRUE(asset);
  const PoseLayout layout(*asset);
  Buffers b(asset->cycle().joint_count());
  LegSolve legs[kSideCount];
  LegWriteJob job;
  job.asset = asset.get();
  job.layout = &layout;
  job.legs = legs;
  job.local = b.local;
  job.model = b.model;
  job.scratch = b.scratch;
  ASSERT_TRUE(job.validate().ok());
  auto refused = [](const LegWriteJob& x) {
    EXPECT_EQ(x.validate().code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(x.run().code(), StatusCode::kInvalidArgument);
  };
  {
    LegWriteJob x = job;
    x.legs = std::span<const LegSolve>(legs, 1);
    refused(x);
  }
  for (float drop : {-0.01f, std::numeric_limits<float>::quiet_NaN(),
                     std::numeric_limits<float>::infinity()}) {
    LegWriteJob x = job;
    x.pelvis_drop = drop;
    refused(x);
  }
  {
    LegWriteJob x = job;
    x.scratch = {};
    refused(x);
  }
  {
    LegWriteJob x = job;
    x.asset = nullptr;
    refused(x);
  }
}

}  // namespace
}  // namespace gait
