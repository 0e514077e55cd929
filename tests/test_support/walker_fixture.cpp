#include "walker_fixture.h"

#include "gait/offline/bake.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"

namespace gait::test {

Result<CycleAnalysis> analysis_of(const Character& character) {
  Result<LegMap> legs = detect_leg_map(character.skeleton);
  if (!legs.ok()) return legs.status();
  return analyze_cycle(character, *legs);
}

Result<CycleAnalysis> walker_analysis() { return analysis_of(builtin_character()); }

ParamBox small_box() {
  ParamBox b;
  b.turn = {-1.5f, 1.5f, 7};
  b.stride = {0.0f, 1.5f, 8};
  b.facing = {-0.6f, 0.6f, 3};
  b.cadence = {0.6f, 1.4f, 3};
  b.refine_levels = 0;
  return b;
}

std::shared_ptr<const MotionAsset> small_bake(const Cycle& cycle) {
  BakeOptions o;
  o.box = small_box();
  Result<BakeResult> b = bake(cycle, o);
  return b.ok() ? b->asset : nullptr;
}

std::shared_ptr<const MotionAsset> small_walker_asset() {
  Result<CycleAnalysis> a = walker_analysis();
  return a.ok() ? small_bake(a->cycle) : nullptr;
}

const std::shared_ptr<const ParamIndex>& small_walker_index() {
  static const std::shared_ptr<const ParamIndex> index = [] {
    std::shared_ptr<const MotionAsset> asset = small_walker_asset();
    if (!asset) return std::shared_ptr<const ParamIndex>();
    Result<std::shared_ptr<const ParamIndex>> i = ParamIndex::build(asset);
    return i.ok() ? *i : std::shared_ptr<const ParamIndex>();
  }();
  return index;
}

std::shared_ptr<const MotionAsset> coarse_walker_asset() {
  Result<CycleAnalysis> a = walker_analysis();
  if (!a.ok()) return nullptr;
  BakeOptions o;
  o.box.turn.count = 9;
  o.box.stride.count = 9;
  o.box.facing.count = 5;
  o.box.cadence.count = 3;
  o.box.refine_levels = 0;
  Result<BakeResult> b = bake(a->cycle, o);
  return b.ok() ? b->asset : nullptr;
}

}  // namespace gait::test
