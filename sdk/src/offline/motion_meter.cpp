#include "gait/offline/motion_meter.h"

#include <algorithm>
#include <cmath>

#include "gait/core/fk.h"
#include "gait/runtime/cycle.h"
#include "gait/runtime/deformation.h"

namespace gait {
namespace {

constexpr float kPopFactor = 1.5f;  // a joint faster than this x the source's peak pops

void world_joints(const Controller& c, std::vector<Vec3>* out) {
  const auto model = c.model_pose();
  const Transform root = c.root_transform();
  out->resize(model.size());
  for (size_t j = 0; j < model.size(); ++j) (*out)[j] = transform_point(root, model[j].translation);
}

}  // namespace

float skate_weight(float h) { return 2.0f - std::exp2(std::max(h, 0.0f) / kSkateHeight); }

MotionMeter::MotionMeter(const MotionAsset& asset, float dt) : asset_(asset), dt_(dt) {
  const Cycle& cyc = asset.cycle();
  for (int s = 0; s < kSideCount; ++s) {
    const int foot = cyc.legs.legs[s].foot;
    const int tip = asset.leg(static_cast<Side>(s)).tip;
    tip_[s] = tip != kNoJoint ? tip : foot;
    base_ankle_[s] = base_tip_[s] = 1e9f;
    for (int f = 0; f < cyc.frame_count; ++f) {
      base_ankle_[s] = std::min(base_ankle_[s], asset.model(f)[foot].translation.y);
      base_tip_[s] = std::min(base_tip_[s], asset.model(f)[tip_[s]].translation.y);
    }
  }
  // The source walking straight at its own speed, sampled at this tick:
  // the largest world-space speed of any joint over two cycles.
  const int joints = cyc.joint_count();
  const DeformParams neutral{0.0f, 1.0f, 0.0f, 1.0f};
  const float du = dt * cyc.fps;
  std::vector<Transform> local(joints), model(joints);
  std::vector<Vec3> prev(joints), cur(joints);
  PathState path;
  float u = 0.0f;
  for (int t = 0; t * du <= 2.0f * cyc.frame_count; ++t) {
    const float w = std::fmod(u, static_cast<float>(cyc.frame_count));
    const int i0 = std::min(static_cast<int>(w), cyc.frame_count - 1);
    const auto a = cyc.frame(i0), b = cyc.frame((i0 + 1) % cyc.frame_count);
    for (int j = 0; j < joints; ++j) local[j] = lerp(a[j], b[j], w - i0);
    local_to_model_unchecked(cyc.skeleton.parents, local, model);
    const Transform root = root_transform(cyc, neutral, path, u);
    for (int j = 0; j < joints; ++j) cur[j] = transform_point(root, model[j].translation);
    if (t > 0)
      for (int j = 0; j < joints; ++j)
        source_peak_ = std::max(source_peak_, glm::length(cur[j] - prev[j]) / dt);
    std::swap(prev, cur);
    advance_path(cyc, neutral, u, u + du, &path);
    u += du;
  }
  source_peak_ = std::max(source_peak_, 1e-3f);
}

void MotionMeter::add_tick(const Controller& c, bool count) {
  world_joints(c, &now_);
  const bool standing = c.state() == LocomotionState::kStanding;
  // Motion after the character reports standing, until it walks again.
  if (standing && !standing_) stand_ = now_;
  standing_ = standing;
  if (standing)
    for (size_t j = 0; j < now_.size(); ++j)
      standing_motion_ = std::max(standing_motion_, glm::length(now_[j] - stand_[j]));
  if (count) {
    ++ticks_;
    if (have_prev_) {
      float fastest = 0.0f;
      for (size_t j = 0; j < now_.size(); ++j)
        fastest = std::max(fastest, glm::length(now_[j] - prev_[j]) / dt_);
      peak_ = std::max(peak_, fastest);
      if (fastest > kPopFactor * source_peak_) ++pop_ticks_;
    }
    // Contact skate: the point the source has on the ground, per phase.
    const Cycle& cyc = asset_.cycle();
    const auto model = c.model_pose();
    for (int s = 0; s < kSideCount; ++s) {
      const FootPhase ph = c.foot(static_cast<Side>(s)).phase;
      const int foot = cyc.legs.legs[s].foot;
      const Vec3 pts[2] = {now_[static_cast<size_t>(foot)], now_[static_cast<size_t>(tip_[s])]};
      const float h[2] = {model[foot].translation.y - base_ankle_[s],
                          model[tip_[s]].translation.y - base_tip_[s]};
      // Ankle in Landing, ankle and toe in Supporting, toe in Departing:
      // across a tick at both ends of which the point is in contact (the
      // tick that lands a foot ends its swing; the one that lifts it starts
      // the next). Walking backward the toe lands first and the heel leaves
      // last: toe in Landing, ankle in Departing.
      const FootPhase was = prev_phase_[s];
      const bool back = c.walking_backward();
      const FootPhase heel_phase = back ? FootPhase::kDeparting : FootPhase::kLanding;
      const FootPhase toe_phase = back ? FootPhase::kLanding : FootPhase::kDeparting;
      const bool ankle = (ph == heel_phase || ph == FootPhase::kSupporting) &&
                         (was == heel_phase || was == FootPhase::kSupporting);
      const bool toe = (ph == FootPhase::kSupporting || ph == toe_phase) &&
                       (was == FootPhase::kSupporting || was == toe_phase);
      if (have_prev_) {
        for (int p = 0; p < 2; ++p) {
          if (!(p == 0 ? ankle : toe) || !(h[p] < kSkateHeight)) continue;
          const Vec3 d = pts[p] - prev_contact_[s][p];
          contact_skate_ += std::hypot(d.x, d.z) * skate_weight(h[p]);
        }
      }
      prev_contact_[s][0] = pts[0];
      prev_contact_[s][1] = pts[1];
      prev_phase_[s] = ph;
    }
    have_prev_ = true;
  }
  std::swap(prev_, now_);
}

void MotionMeter::finish(FollowMeasures* m) const {
  const double seconds = ticks_ * static_cast<double>(dt_);
  m->foot_skate_contact_cm_s =
      seconds > 0.0 ? static_cast<float>(100.0 * contact_skate_ / seconds) : 0.0f;
  m->source_joint_speed_peak_mps = source_peak_;
  m->joint_speed_peak_ratio = peak_ / source_peak_;
  m->pop_ticks = pop_ticks_;
  m->standing_motion_mm = 1000.0f * standing_motion_;
}

}  // namespace gait
