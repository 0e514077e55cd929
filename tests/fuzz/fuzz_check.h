// Shared oracles of the fuzz harnesses: what every loader promises about its
// answer, checked on each input. A broken promise aborts, which libFuzzer
// reports as a crash with the input that caused it.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <string>

#include "gait/core/math.h"
#include "gait/core/status.h"
#include "gait/offline/character.h"

namespace gait::fuzz {

[[noreturn]] inline void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "FUZZ ORACLE FAILED: %s %s\n", what, detail.c_str());
  std::abort();
}

inline void require(bool ok, const char* what, const std::string& detail = {}) {
  if (!ok) fail(what, detail);
}

// An error: a documented code and a non-empty message naming the source.
inline void check_error(const Status& s, const std::string& source,
                        std::initializer_list<StatusCode> allowed) {
  require(!s.ok(), "an error Status is ok");
  bool listed = false;
  for (StatusCode c : allowed) listed = listed || c == s.code();
  require(listed, "undocumented status code", s.to_string());
  require(s.code() != StatusCode::kInternal, "kInternal", s.to_string());
  require(!s.message().empty(), "empty error message");
  require(s.message().find(source) != std::string::npos, "message does not name the source",
          s.to_string());
}

inline bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline bool finite(const Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
inline bool finite(const Transform& t) {
  return finite(t.translation) && finite(t.rotation) && finite(t.scale);
}

// A success: a consistent skeleton and clip, every number finite.
inline void check_character(const Character& c) {
  const Status sk = c.skeleton.validate();
  require(sk.ok(), "accepted skeleton does not validate", sk.to_string());
  const Status cl = c.clip.validate();
  require(cl.ok(), "accepted clip does not validate", cl.to_string());
  require(c.clip.joint_count == c.skeleton.joint_count(), "clip/skeleton joint count mismatch");
  require(c.clip.frame_count >= 1, "accepted clip has no frames");
  require(std::isfinite(c.clip.fps) && c.clip.fps > 0.0f, "accepted clip fps not positive");
  for (const Transform& t : c.skeleton.rest) require(finite(t), "non-finite rest transform");
  for (const Transform& t : c.clip.locals) require(finite(t), "non-finite clip transform");
  if (c.mesh) {
    const SkinnedMesh& m = *c.mesh;
    require(m.normals.size() == m.positions.size(), "mesh normals/positions mismatch");
    require(m.joints.size() == m.positions.size(), "mesh joints/positions mismatch");
    require(m.weights.size() == m.positions.size(), "mesh weights/positions mismatch");
    for (const Vec3& p : m.positions) require(finite(p), "non-finite mesh position");
    for (uint32_t i : m.indices) require(i < m.positions.size(), "mesh index out of range");
    for (const auto& j : m.joints)
      for (int k = 0; k < 4; ++k)
        require(j[k] < c.skeleton.joint_count(), "mesh joint index out of range");
  }
}

}  // namespace gait::fuzz
