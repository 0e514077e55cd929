// Internal (not installed): the steps of analyze_cycle() (cycle_analysis.h),
// one concern a file:
//   cycle_source.cpp   the source take: world poses, the floor, root motion
//                      derived from the stance feet, facing, pose features,
//                      contacts and the period estimate;
//   cycle_window.cpp   which source frames become the cycle: candidate
//                      windows, their seams, and the rules that choose one;
//   cycle_loop.cpp     the closed loop: root trajectory, root-relative
//                      poses, the residual spread over the cycle, the
//                      canonical frame, resampling to the target rate;
//   cycle_phases.cpp   foot contacts and the four phases per foot, and the
//                      cycle's start in the right foot's flight;
//   cycle_analysis.cpp the checks, the order of the steps, and the report.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gait/core/leg_map.h"
#include "gait/core/math.h"
#include "gait/core/skeleton.h"
#include "gait/core/status.h"
#include "gait/offline/character.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/runtime/cycle.h"

namespace gait::cycle_steps {

inline Vec2 xz(const Vec3& v) { return {v.x, v.z}; }

// ---- foot contacts (cycle_phases.cpp) --------------------------------------

inline constexpr int kPointsPerFoot = 2;  // ankle and toe (or the foot's tip)

// Ground contact points of one foot.
struct FootPoints {
  int joint[kPointsPerFoot] = {kNoJoint, kNoJoint};
  int count = 0;
};

// The foot and its toe; without a toe joint, the foot's first child.
FootPoints foot_points(const Skeleton& s, const LegJoints& leg);

// Marks the runs of `on` shorter than min_len as off, then fills off-gaps
// shorter than min_len, treating the signal as circular or, when not,
// keeping the runs that touch either end.
void clean_runs(std::vector<bool>& on, int min_len, bool circular);

// ---- the source take (cycle_source.cpp) ------------------------------------

// Pose features per frame: joint positions in the frame of the hips'
// ground projection and facing, for seam matching.
struct Features {
  int joints = 0;
  std::vector<Vec3> q;  // frames * joints
  const Vec3* frame(int i) const { return q.data() + static_cast<size_t>(i) * joints; }
};

// The searched source frames [first, first + frames) as the later steps
// read them.
struct SourceTake {
  const Skeleton* skeleton = nullptr;
  const LegMap* legs = nullptr;
  int first = 0;   // first source frame
  int frames = 0;
  int joints = 0;
  float fps = 0.0f;  // the clip's rate
  float dt = 0.0f;   // 1 / fps (s)
  float leg = 0.0f;  // leg length in the rest pose (m)
  // Model (= world) space of every frame (frames * joints); x and z include
  // the root motion when it was derived from the stance feet.
  std::vector<Transform> model;
  FootPoints feet[kSideCount];
  // Lowest y of each foot point over the take, and the floor fitted under
  // the lowest points: floor_a + floor_b * frame (m).
  float base_point[kSideCount][kPointsPerFoot] = {};
  double floor_a = 0.0, floor_b = 0.0;
  bool root_motion_derived = false;  // the clip walked in place
  std::vector<float> yaw;            // facing per frame (rad)
  Features features;
  std::vector<bool> contact[kSideCount];  // per foot and frame
  // The step period (frames): the median of the contact onset intervals;
  // 0 when there are too few onsets.
  int period_estimate = 0;

  Vec3& pos(int f, int joint) {
    return model[static_cast<size_t>(f) * joints + joint].translation;
  }
  const Vec3& pos(int f, int joint) const {
    return model[static_cast<size_t>(f) * joints + joint].translation;
  }
  // Height of point p of a foot above the fitted floor (m).
  float height(int f, int side, int p) const {
    return pos(f, feet[side].joint[p]).y - base_point[side][p] -
           static_cast<float>(floor_a + floor_b * f);
  }
};

// The take of `frames` source frames from `first`; `leg` is the rest pose's
// leg length (m). The clip, skeleton and legs are already checked.
SourceTake read_source_take(const Character& ch, const LegMap& legs, int first, int frames,
                            float leg, const CycleAnalysisOptions& o);

// ---- the window (cycle_window.cpp) -----------------------------------------

struct CycleWindow {
  // kWindow: frames [start, start + length] with the last identified with
  // the first; kWrap: the whole take [0, length) as a loop, its frame N made
  // from frame 0.
  enum class Mode { kWindow, kWrap } mode = Mode::kWrap;
  int start = 0;
  int length = 0;            // cycle length in source frames
  float seam_error = 1e9f;   // m
  // How a take longer than a few cycles chose (CycleReport's fields).
  float peak_speed = 0.0f;
  std::string selection = "the whole clip is one cycle";
  std::vector<CycleCandidate> candidates;
};

CycleWindow choose_cycle_window(const SourceTake& take);

// ---- the closed loop (cycle_loop.cpp) --------------------------------------

// The cycle of the window: skeleton, legs, frame count, rate, locals and
// root (phases not yet set), resampled to about target_fps.
Cycle close_cycle(const Character& ch, const SourceTake& take, const CycleWindow& window,
                  float target_fps);

// ---- phases (cycle_phases.cpp) ---------------------------------------------

// Sets the phases of both feet on the closed cycle, then moves its start to
// the middle of the right foot's flight. Errors name `who` and the foot.
Status set_phases(Cycle* c, const FootPoints feet[kSideCount], float leg,
                  const CycleAnalysisOptions& o, const std::string& who);

}  // namespace gait::cycle_steps
