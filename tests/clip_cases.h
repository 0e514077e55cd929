// The clips every integration test runs on: the built-in walker and the
// walks in ../shared/data that import.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "gait/offline/bake.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"
#include "test_support.h"

namespace gait::test {

struct ClipCase {
  std::string name;
  std::string file;  // relative to the data dir; empty = built-in walker
};

inline std::vector<ClipCase> walking_clips() {
  return {{"builtin", ""},
          {"cmu_02_01", "bvh/cmu_02_01_walk.bvh"},
          {"cmu_16_15", "bvh/cmu_16_15_walk.bvh"},
          {"cesium_man", "gltf/CesiumMan.glb"}};
}

inline std::string clip_case_name(const testing::TestParamInfo<ClipCase>& info) {
  return info.param.name;
}

// Imports and analyses a clip case. Empty Result status kNotFound when the
// data folder is absent (the caller skips or fails, see GAIT_REQUIRE_DATA).
inline Result<CycleAnalysis> analyze_case(const ClipCase& c, Character* character = nullptr) {
  Character ch;
  if (c.file.empty()) {
    ch = builtin_character();
  } else {
    const auto dir = data_dir();
    if (dir.empty()) return Status{StatusCode::kNotFound, "no test data"};
    Result<Character> r = import_character((dir / c.file).string());
    if (!r.ok()) return r.status();
    ch = std::move(r).value();
  }
  Result<LegMap> legs = detect_leg_map(ch.skeleton);
  if (!legs.ok()) return legs.status();
  Result<CycleAnalysis> a = analyze_cycle(ch, *legs);
  if (character) *character = std::move(ch);
  return a;
}

// The default bake of a clip case.
inline Result<BakeResult> bake_case(const ClipCase& c, int threads = 0) {
  Result<CycleAnalysis> a = analyze_case(c);
  if (!a.ok()) return a.status();
  BakeOptions o;
  o.threads = threads;
  return bake(a->cycle, o);
}

}  // namespace gait::test

// Skips (or, under CI, fails) a data clip case when the data is absent.
#define GAIT_REQUIRE_CASE_DATA(clip_case)                               \
  if (!(clip_case).file.empty()) {                                      \
    GAIT_REQUIRE_DATA(gait_case_data_dir_);                             \
    (void)gait_case_data_dir_;                                          \
  }
