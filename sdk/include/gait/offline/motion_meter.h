// Measures of the whole body and of the contacts, tick by tick, for any
// walk of a Controller (simulate_follow() uses it; so can a caller that
// drives its own controller): the contact skate, the joints' world-space
// speeds against the source's own peak, and any motion after the
// character reports standing.
#pragma once

#include <vector>

#include "gait/offline/path_eval.h"
#include "gait/runtime/controller.h"

namespace gait {

// H of the soft-weighted skate (m): a point this high above its lowest in
// the cycle weighs nothing, one at its lowest weighs 1.
inline constexpr float kSkateHeight = 0.033f;
// The soft weight of a point h above its lowest: 2 - 2^(h / H), for h < H.
float skate_weight(float h);

class MotionMeter {
 public:
  // `dt`: the tick (s). The source's own largest joint speed is measured
  // here, walking straight at its own speed with the same tick.
  MotionMeter(const MotionAsset& asset, float dt);

  // The contact points' reference heights: the lowest of the ankle and of
  // the toe tip (the ankle when the leg has none) over the cycle, root space.
  float base_ankle(Side s) const { return base_ankle_[static_cast<int>(s)]; }
  float base_tip(Side s) const { return base_tip_[static_cast<int>(s)]; }
  int tip(Side s) const { return tip_[static_cast<int>(s)]; }

  // After each tick of `c`; `count` = false for the ticks that only hold
  // the stand after arrival, which add to the standing measure alone.
  void add_tick(const Controller& c, bool count = true);
  // Fills foot_skate_contact_cm_s, joint_speed_peak_ratio, pop_ticks,
  // source_joint_speed_peak_mps and standing_motion_mm.
  void finish(FollowMeasures* m) const;

 private:
  const MotionAsset& asset_;
  float dt_;
  float source_peak_ = 0.0f;  // m/s
  float base_ankle_[kSideCount] = {}, base_tip_[kSideCount] = {};
  int tip_[kSideCount] = {};
  std::vector<Vec3> now_, prev_, stand_;  // world joint positions
  bool have_prev_ = false, standing_ = false;
  Vec3 prev_contact_[kSideCount][2];
  FootPhase prev_phase_[kSideCount] = {FootPhase::kFlying, FootPhase::kFlying};
  double contact_skate_ = 0.0;  // m, summed
  int ticks_ = 0;
  float peak_ = 0.0f;
  int pop_ticks_ = 0;
  float standing_motion_ = 0.0f;  // m
};

}  // namespace gait
