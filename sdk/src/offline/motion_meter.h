// What path following measures of the whole body and of the contacts, tick
// by tick (path_eval.cpp): the contact skate, the joints' world-space
// speeds against the source's own peak, and any motion after the
// character reports standing.
#pragma once

#include <vector>

#include "gait/offline/path_eval.h"
#include "gait/runtime/controller.h"

namespace gait {

class MotionMeter {
 public:
  // `dt`: the tick (s). The source's own largest joint speed is measured
  // here, walking straight at its own speed with the same tick.
  MotionMeter(const MotionAsset& asset, float dt);

  // After each tick of `c` (`count` = false for ticks that only hold the
  // stand at the end, which add to the standing measure alone).
  void add_tick(const Controller& c, bool count = true);
  // Fills foot_skate_contact_cm_s, joint_speed_peak_ratio, pop_ticks,
  // standing_motion_mm and source_joint_speed_peak_mps.
  void finish(FollowMeasures* m) const;

 private:
  const MotionAsset& asset_;
  float dt_;
  float source_peak_ = 0.0f;  // m/s
  float base_ankle_[kSideCount], base_tip_[kSideCount];  // lowest heights (root space)
  int tip_[kSideCount];
  std::vector<Vec3> prev_, stand_;  // world joint positions: last tick, when standing began
  bool have_prev_ = false, standing_ = false;
  Vec3 prev_contact_[kSideCount][2];
  FootPhase prev_phase_[kSideCount] = {FootPhase::kFlying, FootPhase::kFlying};
  double contact_skate_ = 0.0;  // m, summed
  int ticks_ = 0;
  float peak_ = 0.0f;
  int pop_ticks_ = 0;
  float standing_motion_ = 0.0f;  // m
};

// World positions of every joint of `c`'s pose.
void world_joints(const Controller& c, std::vector<Vec3>* out);

}  // namespace gait
