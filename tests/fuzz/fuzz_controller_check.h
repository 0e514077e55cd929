// The controller's output promises (gait/runtime/controller.h): "no NaN ever
// reaches the outputs". Checked after every call the harnesses make.
#pragma once

#include <cmath>
#include <string>

#include "fuzz_check.h"
#include "fuzz_input.h"
#include "gait/runtime/controller.h"

namespace gait::fuzz {

inline void check_controller(const Controller& c, const char* where) {
  const std::string w = where;
  for (const Transform& t : c.local_pose()) require(finite(t), "non-finite local pose", w);
  for (const Transform& t : c.model_pose()) require(finite(t), "non-finite model pose", w);
  require(finite(c.root_transform()), "non-finite root transform", w);
  for (Side s : {Side::kLeft, Side::kRight}) {
    const FootState& f = c.foot(s);
    require(finite(f.ankle_position), "non-finite ankle position", w);
    require(!f.locked || finite(f.lock_position), "non-finite lock position", w);
    require(std::isfinite(f.ik_residual) && f.ik_residual >= 0.0f, "bad ik residual", w);
    require(f.contact >= 0.0f && f.contact <= 1.0f, "contact weight outside [0, 1]", w);
    require(!f.locked || f.lock_position.y == 0.0f, "a lock off the ground", w);
  }
  const DeformParams& p = c.params();
  require(std::isfinite(p.turn) && std::isfinite(p.stride) && std::isfinite(p.facing) &&
              std::isfinite(p.cadence),
          "non-finite deformation parameters", w);
  require(std::isfinite(c.quality()), "non-finite quality", w);
  const float n = static_cast<float>(c.asset().cycle().frame_count);
  require(c.cycle_frame() >= 0.0f && c.cycle_frame() < n, "phase outside [0, N)",
          w + ": " + std::to_string(c.cycle_frame()));
  require(std::isfinite(c.position().x) && std::isfinite(c.position().y),
          "non-finite position", w);
  require(std::isfinite(c.path_heading()), "non-finite path heading", w);
  require(std::isfinite(c.speed()) && c.speed() >= 0.0f, "bad speed", w);
  require(std::isfinite(c.stopping_distance()) && c.stopping_distance() >= 0.0f,
          "bad stopping distance", w);
}

inline void apply_setup(uint8_t byte, ControllerSettings* s) {
  const Setup setup = decode_setup(byte);
  s->mode = static_cast<ControllerMode>(setup.mode);
  s->max_speed = setup.max_speed;
  s->max_substep = setup.max_substep;
  s->max_tick = setup.max_tick;
}

}  // namespace gait::fuzz
