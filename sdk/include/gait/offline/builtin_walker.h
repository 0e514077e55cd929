// The built-in procedural humanoid walker: the SDK's default input when the
// user gives no file. One self-concatenating walk cycle built from clinical
// gait data (Winter; Perry), with root motion derived from the planted foot
// (planted the way Gait's foot repair expects: ankle in mid stance, toe joint
// in push-off), and a simple skinnable capsule body.
#pragma once

#include "gait/core/status.h"
#include "gait/offline/character.h"

namespace gait {

struct WalkerOptions {
  // One cycle, like the paper's clip; [8, 1000].
  int frames = 37;
  // 37 frames at 30 fps = 1.23 s, a slow walk (~98 steps/min); [1, 1000].
  float fps = 30.0f;
  // Standing height (m); [0.5, 2.5]. Every length and the speed scale with
  // it, the angles do not.
  float height = 1.75f;
  // Scales the step length (tests only); [0.5, 1.5]. It scales the hip's
  // flexion/extension swing about its mid-range; the root motion is still
  // derived from the planted feet, so they stay planted and the stride
  // changes roughly in proportion (0.8: 1.05 m, 1.2: 1.59 m). The other
  // curves are not scaled: below ~0.7 the swing foot skims the ground (the
  // body is lifted so that it never goes through), and the heel rocker's
  // ankle travel grows with the scale (~1.3 cm at 1, ~2 cm at 1.2).
  float stride_scale = 1.0f;

  // Each field within its documented range; the message names the field, the
  // range and the value found.
  Status validate() const;
};

// A plausible human walk cycle: a Character with
// - skeleton: 21 joints with Mixamo/CMU names (Hips root; Spine, Spine1, Neck,
//   Head; Left/Right Shoulder, Arm, ForeArm, Hand; Left/Right UpLeg, Leg, Foot,
//   ToeBase), so detect_leg_map() finds it. Rest pose: standing straight, arms
//   hanging down, every rest rotation the identity, Y up, facing +Z, the left
//   leg on the +X side. Proportions of a 1.75 m human: thigh 0.45 m, shin
//   0.43 m, ankle 0.08 m above the sole, the toe joint 0.14 m ahead of the
//   ankle and 0.025 m above the sole, heel 0.06 m behind the ankle.
// - clip "walk": `frames` frames at `fps`, one cycle with no duplicated last
//   frame (frame `frames` would be frame 0 moved by one stride along +Z).
//   Frame i is phase i / frames of the cycle; phase 0 is the left heel strike,
//   the right one is at 0.5. The hips carry the world motion (Y up, walking
//   along +Z from x = z = 0, the lowest sole point on y = 0). Each foot, from
//   its heel strike (phases of its own cycle): the heel touches first and the
//   foot rolls down on it, flat by 0.08 (the ankle joint moves ~1.3 cm
//   meanwhile); then the ankle joint stays put (within ~1 mm) until the heel
//   rises at ~0.28-0.30; then the foot pivots about the toe joint, which stays
//   put (within ~1 mm) until toe-off at ~0.6. The root motion is what keeps the
//   foot planted (rolling without slip on the heel, then on the flat sole,
//   then on the toes); in the second double support the trailing leg's knee
//   and ankle hold its toe joint in place while the leading foot carries
//   the body. With the defaults: stride ~1.32 m, ~1.07 m/s, stance ~62% per
//   foot, double support ~23%.
// - mesh: one capsule per bone, each vertex bound to its bone (limbs blend with
//   the parent bone near the proximal joint; feet and toes are rigid),
//   mid-grey, ~10k triangles; inverse bind = inverse rest model transforms.
// name "builtin_walker", source "<builtin>", clip_name "walk". Deterministic.
// Invalid option fields (see WalkerOptions::validate) are replaced by their
// defaults; use try_make_builtin_walker() to get the error instead.
Character make_builtin_walker(const WalkerOptions& options = {});

// Same, but returns options.validate()'s error for invalid options.
Result<Character> try_make_builtin_walker(const WalkerOptions& options);

}  // namespace gait
