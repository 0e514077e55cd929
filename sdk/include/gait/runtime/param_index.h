// ParamIndex: a FLANN k-d tree over the valid quality samples of an asset,
// keyed by outcome (what a deformation does), so a desired motion finds the
// nearest deformation that keeps the chosen quality.
//
// The key of an outcome o is 4-D and normalized, so one unit on each axis
// counts the same:
//   ( o.speed_along   / speed_unit,
//     o.speed_across  / speed_unit,
//     o.turn_rate     / turn_rate_unit,
//     wrap(o.facing_offset) / facing_unit )
// wrap() maps an angle to [-pi, pi]. The facing offset is an angle, so its
// difference is the wrapped one: facings of +3.1 and -3.1 rad are 0.083 rad
// apart, not 6.2. The distance of a sample to a query is the Euclidean norm
// of the key difference with that wrapped facing term; it is exact (the tree
// is searched a second time across the +-pi seam when the seam is closer
// than the k-th neighbour found), not an approximation.
//
// An index is immutable after build() and shared (std::shared_ptr<const>) by
// any number of controllers on any number of threads. What a caller keeps
// from one query to the next (the frame-coherence cache) lives in a
// caller-owned ParamIndex::Context, never in the index.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "gait/core/status.h"
#include "gait/runtime/motion_asset.h"

namespace gait {

struct ParamIndexOptions {
  // The paper's controllable quality: samples below it are left out, as are
  // discarded (invalid) samples whatever their quality. [0, 1]; the default
  // 0 keeps every valid sample. Each 0.1 of it is a real trade of coverage
  // for quality (the graded terms of quality.h; the coverage curve of
  // docs/quality-space.md): 0.5 keeps the samples up to 87 % of the way
  // from the source to every failure edge, 0.9 up to 63 %.
  float min_quality = 0.0f;
  // Neighbours considered per query (1..ParamIndex::kMaxNeighbours).
  int k = 16;
  // The choice among the k: normalized distance + quality_weight * e / (e +
  // max_ik_error) + stride_weight * |stride - 1|, lowest wins, where e is
  // the sample's IK error (QualitySample::ik_error; the share is 0 where its
  // IK reaches every goal). Finite and >= 0; both 0 = the plain nearest
  // neighbour. The graded quality is min_quality's: it decides which
  // samples there are to choose from, not which of the nearest wins.
  float quality_weight = 0.25f;
  // Preference for the source's own stride length: a stride s != 1 makes
  // the animated foot slide by (s - 1) strides under the planted one during
  // stance, a gap the foot repair must close when the foot lifts (skate),
  // while the same speed from cadence needs no repair.
  float stride_weight = 1.5f;
  // Normalization of the outcome key: metres per second for the two speeds,
  // radians per second for the turn rate, radians for the facing offset.
  // A difference of one unit of each counts the same. Finite and > 0.
  float speed_unit = 0.25f;
  float turn_rate_unit = 0.5f;
  float facing_unit = 0.35f;
};

struct ParamQuery {
  Outcome desired;  // speed along/across the facing, turn rate, facing offset (any angle)
};

// Whether a sample qualifies for an index of `min_quality`: valid, quality
// >= min_quality and a finite outcome. ParamIndex::build() keeps exactly
// these.
bool qualifies(const QualitySample& sample, float min_quality);

// The outcome that asks for moving at `speed` (m/s over the ground) with the
// body `facing` (rad) off the direction of travel, turning at `turn_rate`
// (rad/s): the speed split along and across the facing direction (a body
// facing left of the travel walks to its right: speed_across < 0).
Outcome outcome_of(float speed, float turn_rate, float facing);

struct ParamMatch {
  int sample = -1;       // index into asset.samples()
  float distance = 0.0f; // normalized outcome distance of that sample (key units)
  float score = 0.0f;    // distance + quality_weight * e / (e + max_ik_error)
                         // + stride_weight * |stride - 1| (lower is better)
};

// Deformation parameters solved for a desired motion (ParamIndex::solve).
struct ParamSolution {
  DeformParams params;
  int sample = -1;         // the sample the parameters were solved around
  float quality = 0.0f;    // that sample's quality
  float speed = 0.0f;      // ground speed the parameters give (m/s)
  float turn_rate = 0.0f;  // path turn rate they give (rad/s)
};

class ParamIndex {
 public:
  // The frame-coherence cache of one stream of queries (a controller keeps
  // one per query it repeats). Plain data, caller-owned, any number per
  // index; a default-constructed one is empty. Valid only with the index
  // that filled it.
  struct Context {
    float key[4] = {0.0f, 0.0f, 0.0f, 0.0f};  // key_of() of the last searched query
    float margin2 = -1.0f;  // squared key distance within which its answer holds
    int sample = -1;        // that answer (-1: none yet)
  };

  // Largest k, and the capacity of the per-query neighbour list kept on the
  // stack by find().
  static constexpr int kMaxNeighbours = 64;

  // Builds the tree over the samples that are valid and have
  // quality >= options.min_quality. Fails with
  //   kInvalidArgument  asset is null;
  //   kOutOfRange       an option is outside its documented range (the
  //                     message names the field and the value);
  //   kNotFound         no sample qualifies (the message gives how many
  //                     samples there are, how many are valid and the
  //                     threshold).
  static Result<std::shared_ptr<const ParamIndex>> build(
      std::shared_ptr<const MotionAsset> asset, const ParamIndexOptions& options = {});

  const MotionAsset& asset() const { return *asset_; }
  const std::shared_ptr<const MotionAsset>& asset_ptr() const { return asset_; }
  const ParamIndexOptions& options() const { return options_; }
  // Number of samples in the tree (those that qualified).
  int size() const { return static_cast<int>(ids_.size()); }
  // Asset sample index of tree point i (0 <= i < size()); ascending in i.
  int sample_of(int i) const { return ids_[static_cast<size_t>(i)]; }
  // Whether the tree holds asset sample `sample` (O(log size())).
  bool holds(int sample) const;
  // A 64-bit FNV-1a hash of what a controller's state depends on: the
  // cycle (skeleton, locals, root frames, phases) and the tree (which
  // samples, their keys and preferences, so the options too). A saved
  // controller state is loaded only into a controller of an index with the
  // same fingerprint.
  uint64_t fingerprint() const { return fingerprint_; }
  // The index of the asset's backward walk (MotionAsset::backward()), built
  // with the same options; null when the asset has none or none of its
  // samples qualifies. It is part of this index: the fingerprint covers it.
  const std::shared_ptr<const ParamIndex>& backward() const { return backward_; }
  // Bytes the index holds besides its asset: the object, its arrays and
  // FLANN's tree (FLANN's own count of its pool and arrays).
  size_t memory_size() const;
  // The slowest walk straight ahead, facing the path, that solve() gives at
  // the speed asked (within kSlowestWalkTolerance), and at every speed asked
  // up to kSlowestWalkRun faster: asked for less, it may give more (the
  // quality space has nothing valid slower, or a faster sample is preferred
  // there), so a controller asked for less stands instead (m/s; 0 when it
  // walks as slowly as asked all the way down). Found by build(), from
  // solve() itself, in 0.01 m/s steps up to 3 m/s.
  float slowest_walk() const { return slowest_walk_; }
  static constexpr float kSlowestWalkTolerance = 0.01f;  // m/s, plus 2 % of the speed
  static constexpr float kSlowestWalkRun = 0.05f;        // m/s

  // The best (lowest score) of the k nearest qualifying samples; ties go to
  // the nearer, then to the lower sample index. Errors: kInvalidArgument
  // when `best` is null or the query is not finite (*best is left alone).
  //
  // Thread-safe: const, no shared mutable state; call it from any number of
  // threads at once. Allocation: the neighbour list lives on the stack, but
  // FLANN 1.9.2's KDTreeSingleIndex::findNeighbors makes one std::vector of
  // 4 floats per tree search (its per-dimension bound; 16 bytes, served by
  // the thread's malloc cache), i.e. one small heap allocation per call, two
  // when the search crosses the +-pi facing seam. Nothing else allocates.
  Status find(const ParamQuery& query, ParamMatch* best) const;

  // The sample find() gives for `query`, through `context`: while the query
  // is within the context's margin of the last one searched, the answer is
  // the same without a search. Moving a query by d (key units) changes every
  // distance and score by at most d, so the answer holds while d is under
  // half the lead of the best score over the second best among the k, and
  // over the (k+1)-th nearest distance (the least score a sample from
  // outside the k can reach; scores are distance + a term >= 0), less a
  // margin for rounding. Otherwise it searches (allocating as find() does)
  // and refreshes the context. Errors as find(), and kInvalidArgument when
  // `context` or `sample` is null; on error the context is left alone.
  Status find(const ParamQuery& query, Context* context, int* sample) const;

  // The parameters that give a desired ground speed (m/s, >= 0), path turn
  // rate (rad/s) and facing offset (rad): the sample find() gives for
  // outcome_of(speed, turn_rate, facing), then, on each grid axis (turn,
  // stride, facing), the value that gives the motion exactly, kept between
  // the sample and its grid neighbours that qualify too (toward one that does
  // not, or off the grid, the sample's own value); cadence stays the
  // sample's. Errors as find(context); kInvalidArgument when `out` is null.
  Status solve(float speed, float turn_rate, float facing, Context* context,
               ParamSolution* out) const;

  // Up to `out.size()` nearest qualifying samples, nearest first (ties to the
  // lower sample index); *count gets how many (min(out.size(), size())).
  // `out` may be larger than k; an empty `out` gives *count = 0. Each match
  // carries its score as in find(). Same errors, thread-safety and
  // allocation as find(); kInvalidArgument also when `count` is null.
  Status nearest(const ParamQuery& query, std::span<ParamMatch> out, int* count) const;

  // The same answer as find() by scanning every tree point (the k nearest by
  // a full scan, then the same choice): for tests and benchmarks. Same
  // errors; no allocation.
  Status find_brute_force(const ParamQuery& query, ParamMatch* best) const;

  // The normalized key of an outcome (see the top of this file); the facing
  // component is wrapped into [-pi, pi] / facing_unit, the others are clamped
  // to +-1e6 units so that distances stay finite for any finite query.
  void key_of(const Outcome& o, float out[4]) const;

  ~ParamIndex();

 private:
  ParamIndex() = default;
  // Distance^2 between two keys with the wrapped facing term.
  float key_distance_sq(const float a[4], const float b[4]) const;
  float neutral_speed_ = 0.0f;  // of the cycle (m/s)
  float slowest_walk_ = 0.0f;
  std::shared_ptr<const MotionAsset> asset_;
  std::shared_ptr<const ParamIndex> backward_;
  ParamIndexOptions options_;
  std::vector<int> ids_;       // sample index of each tree point
  std::vector<float> points_;  // ids_.size() * 4 keys (row-major); FLANN points into it
  std::vector<float> preference_;  // quality and stride terms of the score, per tree point
  uint64_t fingerprint_ = 0;
  float facing_period_ = 0.0f;  // 2 pi / facing_unit: the key's facing period
  float facing_lo_ = 0.0f;      // smallest and largest facing key of the points
  float facing_hi_ = 0.0f;
  struct Tree;                 // FLANN, kept out of the header
  std::unique_ptr<Tree> tree_;
};

}  // namespace gait
