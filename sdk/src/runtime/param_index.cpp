#include "gait/runtime/param_index.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <string>

// FLANN stays in this file (the header only forward-declares Tree).
#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>

// FLANN 1.9.2's headers carry index save/load code that calls liblz4, and the
// virtual saveIndex()/loadIndex() of every index class are instantiated with
// its vtable, but Debian's CMake target flann::flann_cpp does not link liblz4
// (flann.pc does: "Requires: hdf5 liblz4"; upstream flann-lib/flann#384).
// We never save or load a FLANN index, so the references are made weak: the
// link works without liblz4 and uses it when the build links it. Once
// sdk/CMakeLists.txt links lz4 to gait_runtime this block can go.
#pragma weak LZ4_resetStreamHC
#pragma weak LZ4_compress_HC_continue
#pragma weak LZ4_setStreamDecode
#pragma weak LZ4_decompress_safe
#pragma weak LZ4_decompress_safe_continue

namespace gait {

// Why a single exact k-d tree (KDTreeSingleIndex) and not FLANN's randomized
// forest (KDTreeIndex). Measured (scratch comparison, 74,100 grid-shaped 4-D
// points, k = 8, queries near the data): the single tree is exact and took
// ~3 us per query; the randomized forest (1 or 4 trees, checks 32..512) found
// the true nearest neighbour for only 24..85% of queries and took 10 us or
// more, because KDTreeIndex::getNeighbors allocates a heap and a bitset the
// size of the data set on every query. For queries far from every sample it
// was faster at checks = 32 (22 vs 46 us) but right for 18% of them. Its
// "unlimited checks" mode is not exact either (searchLevelExact adds the
// squared gap of every split on the path, which over-estimates the bound
// when a dimension is split twice; 80% right in the same test). A single
// kd-tree is at its best on a 4-D key, and the controller needs the true
// nearest valid sample, so: exact, one tree.
//
// flann::Index<L2<float>> with KDTreeSingleIndexParams builds exactly this
// class behind a virtual pointer, but offers only knnSearch(), which fills a
// KNNResultSet (a std::vector) per call and goes through flann::Matrix
// outputs; holding the class directly lets find() pass its own
// fixed-capacity result set that lives on the stack.
//
// Leaf size, measured on the benchmark's data and queries
// (tests/bench/param_index_bench.cpp), as instructions per find() under
// callgrind over the 4096 queries, since timings on the shared 2-core
// machine were noisy: leaves of 10/16/32/64 points took 14.0k/14.0k/15.5k/
// 19.8k instructions for controller-like queries and 207k/186k/171k/177k for
// arbitrary ones. 16 is the best for the usual case and near the best for
// the worst.
constexpr int kLeafMaxSize = 16;

struct ParamIndex::Tree {
  using Index = flann::KDTreeSingleIndex<flann::L2<float>>;
  Index index;
  Tree(float* points, size_t count)
      : index(flann::Matrix<float>(points, count, 4), flann::KDTreeSingleIndexParams(kLeafMaxSize)) {
    index.buildIndex();
  }
};

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// FNV-1a, 64 bits, over raw bytes.
struct Fnv1a {
  uint64_t h = 14695981039346656037ull;
  void add(const void* data, size_t size) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  template <class T>
  void add_span(std::span<const T> v) {
    const uint64_t n = v.size();
    add(&n, sizeof n);
    add(v.data(), v.size_bytes());
  }
};

uint64_t fingerprint_of(const Cycle& c, const std::vector<int>& ids, const std::vector<float>& points,
                        const std::vector<float>& preference) {
  Fnv1a f;
  f.add(&c.fps, sizeof c.fps);
  f.add(&c.frame_count, sizeof c.frame_count);
  for (const std::string& name : c.skeleton.names) f.add(name.data(), name.size() + 1);
  f.add_span(std::span<const int>(c.skeleton.parents));
  f.add_span(std::span<const Transform>(c.locals));
  f.add_span(std::span<const RootFrame>(c.root));
  for (const auto& ph : c.phases) f.add_span(std::span<const FootPhase>(ph));
  f.add_span(std::span<const int>(ids));
  f.add_span(std::span<const float>(points));
  f.add_span(std::span<const float>(preference));
  return f.h;
}
// Largest magnitude of a key component (units): far beyond any real outcome
// (1e6 * 0.25 m/s), small enough that 4 * (2 * kKeyLimit)^2 is finite.
constexpr float kKeyLimit = 1e6f;

// The k nearest tree points of one query, kept sorted by (squared distance,
// point index) in caller storage (ParamMatch::sample holds the tree point
// index and ::distance the squared distance until the caller converts them).
// Distances are recomputed with ParamIndex's own wrapped key distance, so the
// tree search and the brute-force scan rank by the same numbers, and a point
// reached by both searches (either side of the facing seam) counts once.
template <class DistanceFn>
class NearestSet final : public flann::ResultSet<float> {
 public:
  NearestSet(ParamMatch* storage, int capacity, const DistanceFn& distance)
      : entries_(storage), capacity_(capacity), distance_(distance) {}

  bool full() const override { return count_ == capacity_; }
  int count() const { return count_; }

  // FLANN only adds a point whose distance is below worstDist(); for a point
  // at the same distance as the current worst but with a lower index (which
  // the brute-force scan would keep), report a bound just above the worst.
  float worstDist() const override {
    if (!full()) return std::numeric_limits<float>::max();
    return std::nextafter(entries_[capacity_ - 1].distance,
                          std::numeric_limits<float>::infinity());
  }

  void addPoint(float /*flann_distance*/, size_t index) override {
    const float d = distance_(index);
    const int id = static_cast<int>(index);
    if (full() && !less(d, id, entries_[capacity_ - 1])) return;
    if (dedupe_)
      for (int i = 0; i < count_; ++i)
        if (entries_[i].sample == id) return;  // the same point, the same distance
    int i = full() ? capacity_ - 1 : count_++;
    for (; i > 0 && less(d, id, entries_[i - 1]); --i) entries_[i] = entries_[i - 1];
    entries_[i].sample = id;
    entries_[i].distance = d;
  }

  // Set before a second search of the same query (across the facing seam).
  void set_dedupe(bool on) { dedupe_ = on; }

 private:
  static bool less(float d, int id, const ParamMatch& e) {
    return d < e.distance || (d == e.distance && id < e.sample);
  }
  ParamMatch* entries_;
  int capacity_;
  int count_ = 0;
  bool dedupe_ = false;
  const DistanceFn& distance_;
};

bool finite_outcome(const Outcome& o) {
  return std::isfinite(o.speed_along) && std::isfinite(o.speed_across) &&
         std::isfinite(o.turn_rate) && std::isfinite(o.facing_offset);
}

Status out_of_range(const char* field, const std::string& expected, float value) {
  return {StatusCode::kOutOfRange, std::string("ParamIndexOptions.") + field + " must be " +
                                       expected + ", got " + std::to_string(value)};
}

Status validate(const ParamIndexOptions& o) {
  if (!(o.min_quality >= 0.0f && o.min_quality <= 1.0f))
    return out_of_range("min_quality", "in [0, 1]", o.min_quality);
  if (o.k < 1 || o.k > ParamIndex::kMaxNeighbours)
    return {StatusCode::kOutOfRange, "ParamIndexOptions.k must be in 1.." +
                                         std::to_string(ParamIndex::kMaxNeighbours) +
                                         ", got " + std::to_string(o.k)};
  if (!(std::isfinite(o.quality_weight) && o.quality_weight >= 0.0f))
    return out_of_range("quality_weight", "finite and >= 0", o.quality_weight);
  if (!(std::isfinite(o.stride_weight) && o.stride_weight >= 0.0f))
    return out_of_range("stride_weight", "finite and >= 0", o.stride_weight);
  if (!(std::isfinite(o.speed_unit) && o.speed_unit > 0.0f))
    return out_of_range("speed_unit", "finite and > 0 (m/s)", o.speed_unit);
  if (!(std::isfinite(o.turn_rate_unit) && o.turn_rate_unit > 0.0f))
    return out_of_range("turn_rate_unit", "finite and > 0 (rad/s)", o.turn_rate_unit);
  if (!(std::isfinite(o.facing_unit) && o.facing_unit > 0.0f))
    return out_of_range("facing_unit", "finite and > 0 (rad)", o.facing_unit);
  return Status::Ok();
}

}  // namespace

bool qualifies(const QualitySample& s, float min_quality) {
  return s.valid() && s.quality >= min_quality && finite_outcome(s.outcome);
}

bool ParamIndex::holds(int sample) const {
  return std::binary_search(ids_.begin(), ids_.end(), sample);
}

Outcome outcome_of(float speed, float turn_rate, float facing) {
  Outcome o;
  o.speed_along = speed * std::cos(facing);
  o.speed_across = -speed * std::sin(facing);
  o.turn_rate = turn_rate;
  o.facing_offset = facing;
  return o;
}

ParamIndex::~ParamIndex() = default;

void ParamIndex::key_of(const Outcome& o, float out[4]) const {
  // Clamped so that squared distances stay finite for any finite query (a
  // desired 1e30 m/s would overflow to inf and FLANN would accept no point).
  auto clamp = [](float x) { return std::clamp(x, -kKeyLimit, kKeyLimit); };
  out[0] = clamp(o.speed_along / options_.speed_unit);
  out[1] = clamp(o.speed_across / options_.speed_unit);
  out[2] = clamp(o.turn_rate / options_.turn_rate_unit);
  // remainder() maps any angle into [-pi, pi] (in double, so 2 pi is exact
  // enough that a facing of pi and -pi land a rounding error apart).
  out[3] = static_cast<float>(std::remainder(static_cast<double>(o.facing_offset), kTwoPi) /
                              options_.facing_unit);
}

float ParamIndex::key_distance_sq(const float a[4], const float b[4]) const {
  const float d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  // Both facing keys are in [-P/2, P/2] (P = facing_period_), so the raw
  // difference is in [0, P] and the wrapped one is the smaller way round.
  float d3 = std::fabs(a[3] - b[3]);
  d3 = std::min(d3, std::fabs(facing_period_ - d3));
  return d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3;
}

size_t ParamIndex::memory_size() const {
  return sizeof(ParamIndex) + ids_.capacity() * sizeof(int) +
         (points_.capacity() + preference_.capacity()) * sizeof(float) + sizeof(Tree) +
         static_cast<size_t>(tree_->index.usedMemory()) +
         (backward_ ? backward_->memory_size() : 0);
}

namespace {

// The tie-break's pull away from repair: e / (e + max_ik_error) of the IK
// error e the sample's feet miss their goals by, 0 for a sample whose IK
// reaches every goal. Not the graded quality: that is the threshold, which
// decides the samples there are to choose from, while among near neighbours
// the one whose feet the repair must stretch least is the cleaner choice,
// whatever its distance from the other edges.
float ik_share(const QualitySample& s, float max_ik_error) {
  const float e = std::isfinite(s.ik_error) ? std::max(s.ik_error, 0.0f) : max_ik_error;
  return e > 0.0f ? e / (e + std::max(max_ik_error, 1e-9f)) : 0.0f;
}

}  // namespace

Result<std::shared_ptr<const ParamIndex>> ParamIndex::build(
    std::shared_ptr<const MotionAsset> asset, const ParamIndexOptions& options) {
  if (!asset) return Status{StatusCode::kInvalidArgument, "ParamIndex::build: the asset is null"};
  GAIT_RETURN_IF_ERROR(validate(options));
  std::shared_ptr<ParamIndex> p(new ParamIndex());
  p->asset_ = std::move(asset);
  p->options_ = options;
  p->facing_period_ = static_cast<float>(kTwoPi / options.facing_unit);
  const Cycle& cycle = p->asset_->cycle();
  p->neutral_speed_ = cycle.cycle_length() / cycle.duration();
  const std::span<const QualitySample> samples = p->asset_->samples();
  int valid = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const QualitySample& s = samples[i];
    valid += s.valid();
    // MotionAsset::create rejects non-finite samples; checked again
    // (qualifies()) because a NaN key would poison the tree.
    if (!qualifies(s, options.min_quality)) continue;
    p->ids_.push_back(static_cast<int>(i));
  }
  if (p->ids_.empty())
    return Status{StatusCode::kNotFound,
                  "ParamIndex::build: no quality sample qualifies: the asset has " +
                      std::to_string(samples.size()) + " samples, " + std::to_string(valid) +
                      " valid, none of them with quality >= min_quality " +
                      std::to_string(options.min_quality)};
  const size_t n = p->ids_.size();
  const float max_ik_error = p->asset_->settings().max_ik_error;
  p->points_.resize(n * 4);
  p->preference_.resize(n);
  p->facing_lo_ = std::numeric_limits<float>::max();
  p->facing_hi_ = std::numeric_limits<float>::lowest();
  for (size_t i = 0; i < n; ++i) {
    const QualitySample& s = samples[static_cast<size_t>(p->ids_[i])];
    float* key = &p->points_[i * 4];
    p->key_of(s.outcome, key);
    p->facing_lo_ = std::min(p->facing_lo_, key[3]);
    p->facing_hi_ = std::max(p->facing_hi_, key[3]);
    p->preference_[i] = options.quality_weight * ik_share(s, max_ik_error) +
                        options.stride_weight * std::fabs(s.params.stride - 1.0f);
  }
  p->fingerprint_ = fingerprint_of(cycle, p->ids_, p->points_, p->preference_);
  try {
    p->tree_ = std::make_unique<Tree>(p->points_.data(), n);
  } catch (const std::exception& e) {
    return Status{StatusCode::kInternal,
                  std::string("ParamIndex::build: FLANN failed to build the tree: ") + e.what()};
  }
  // The slowest straight walk solve() gives as asked: the first asked speed
  // from which every ask over the next kSlowestWalkRun is met within the
  // tolerance (the samples near a slow walk can give a faster walk above a
  // slower one: a floor at the first speed met would let a character asked
  // a little more walk faster than asked). At most 301 queries (then 0: no
  // floor is known).
  ParamIndex::Context context;
  const int run = static_cast<int>(std::lround(kSlowestWalkRun / 0.01f));
  int met = 0;  // consecutive asks met, up to this one
  for (int i = 0; i <= 300; ++i) {
    const float asked = 0.01f * static_cast<float>(i);
    ParamSolution s;
    if (!p->solve(asked, 0.0f, 0.0f, &context, &s).ok()) break;
    met = std::fabs(s.speed - asked) <= kSlowestWalkTolerance + 0.02f * asked ? met + 1 : 0;
    if (met > run) {
      p->slowest_walk_ = 0.01f * static_cast<float>(i - run);
      break;
    }
  }
  // The backward walk's own index, when the asset holds one with a sample
  // that qualifies (none is not an error: the controller then walks forward
  // only). It shares the asset's ownership.
  if (const MotionAsset* back = p->asset_->backward()) {
    Result<std::shared_ptr<const ParamIndex>> b =
        build(std::shared_ptr<const MotionAsset>(p->asset_, back), options);
    if (b.ok()) {
      p->backward_ = *std::move(b);
      uint64_t h = p->fingerprint_;
      for (int k = 0; k < 8; ++k) {
        h ^= (p->backward_->fingerprint_ >> (8 * k)) & 0xffu;
        h *= 0x100000001b3ull;  // FNV 64 prime
      }
      p->fingerprint_ = h;
    } else if (b.status().code() != StatusCode::kNotFound) {
      return Status{b.status().code(), "the backward walk: " + b.status().message()};
    }
  }
  return std::shared_ptr<const ParamIndex>(std::move(p));
}

namespace {

// Converts the raw entries of a NearestSet (tree point index, squared
// distance) into matches (sample index, distance, score).
void finish(std::span<ParamMatch> entries, const std::vector<int>& ids,
            const std::vector<float>& preference) {
  for (ParamMatch& m : entries) {
    const size_t point = static_cast<size_t>(m.sample);
    m.distance = std::sqrt(m.distance);
    m.score = m.distance + preference[point];
    m.sample = ids[point];
  }
}

// Where the best match is: the lowest score; ties to the nearer, then to
// the lower sample index. `matches` is not empty.
size_t best_index(std::span<const ParamMatch> matches) {
  size_t b = 0;
  for (size_t i = 1; i < matches.size(); ++i) {
    const ParamMatch& m = matches[i];
    const ParamMatch& best = matches[b];
    if (m.score < best.score ||
        (m.score == best.score &&
         (m.distance < best.distance || (m.distance == best.distance && m.sample < best.sample))))
      b = i;
  }
  return b;
}

ParamMatch best_of(std::span<const ParamMatch> matches) { return matches[best_index(matches)]; }

}  // namespace

Status ParamIndex::nearest(const ParamQuery& query, std::span<ParamMatch> out,
                           int* count) const {
  if (!count) return {StatusCode::kInvalidArgument, "ParamIndex::nearest: count is null"};
  if (!finite_outcome(query.desired))
    return {StatusCode::kInvalidArgument,
            "ParamIndex: the desired outcome has a non-finite value"};
  *count = 0;
  const int capacity = static_cast<int>(std::min(out.size(), ids_.size()));
  if (capacity == 0) return Status::Ok();
  float key[4];
  key_of(query.desired, key);
  auto distance = [&](size_t i) { return key_distance_sq(key, &points_[i * 4]); };
  NearestSet set(out.data(), capacity, distance);
  try {
    // The single tree ignores `checks` (its search is always exact); eps = 0
    // keeps it from pruning early.
    const flann::SearchParams params(flann::FLANN_CHECKS_UNLIMITED, 0.0f, true);
    tree_->index.findNeighbors(set, key, params);
    // Across the seam: the same query with its facing moved by one period
    // finds the points that are near the other way round. Needed only when
    // the nearest possible point that way could beat the worst kept so far.
    float mirrored[4] = {key[0], key[1], key[2],
                         key[3] >= 0.0f ? key[3] - facing_period_ : key[3] + facing_period_};
    const float gap = mirrored[3] < facing_lo_   ? facing_lo_ - mirrored[3]
                      : mirrored[3] > facing_hi_ ? mirrored[3] - facing_hi_
                                                 : 0.0f;
    if (gap * gap <= set.worstDist()) {
      set.set_dedupe(true);
      tree_->index.findNeighbors(set, mirrored, params);
    }
  } catch (const std::exception& e) {
    return {StatusCode::kInternal, std::string("ParamIndex: FLANN search failed: ") + e.what()};
  }
  *count = set.count();
  finish(out.first(static_cast<size_t>(*count)), ids_, preference_);
  return Status::Ok();
}

Status ParamIndex::find(const ParamQuery& query, ParamMatch* best) const {
  if (!best) return {StatusCode::kInvalidArgument, "ParamIndex::find: best is null"};
  ParamMatch buffer[kMaxNeighbours];
  int count = 0;
  GAIT_RETURN_IF_ERROR(
      nearest(query, std::span<ParamMatch>(buffer, static_cast<size_t>(options_.k)), &count));
  if (count == 0) return {StatusCode::kInternal, "ParamIndex::find: the tree returned nothing"};
  *best = best_of(std::span<const ParamMatch>(buffer, static_cast<size_t>(count)));
  return Status::Ok();
}

Status ParamIndex::find_brute_force(const ParamQuery& query, ParamMatch* best) const {
  if (!best) return {StatusCode::kInvalidArgument, "ParamIndex::find_brute_force: best is null"};
  if (!finite_outcome(query.desired))
    return {StatusCode::kInvalidArgument,
            "ParamIndex::find_brute_force: the desired outcome has a non-finite value"};
  float key[4];
  key_of(query.desired, key);
  auto distance = [&](size_t i) { return key_distance_sq(key, &points_[i * 4]); };
  ParamMatch buffer[kMaxNeighbours];
  const int capacity = std::min(options_.k, size());
  NearestSet set(buffer, capacity, distance);
  for (size_t i = 0; i < ids_.size(); ++i) set.addPoint(0.0f, i);
  const int count = set.count();
  finish(std::span<ParamMatch>(buffer, static_cast<size_t>(count)), ids_, preference_);
  *best = best_of(std::span<const ParamMatch>(buffer, static_cast<size_t>(count)));
  return Status::Ok();
}

Status ParamIndex::find(const ParamQuery& query, Context* context, int* sample) const {
  if (!context || !sample)
    return {StatusCode::kInvalidArgument, "ParamIndex::find: context and sample are required"};
  if (!finite_outcome(query.desired))
    return {StatusCode::kInvalidArgument,
            "ParamIndex: the desired outcome has a non-finite value"};
  float key[4];
  key_of(query.desired, key);
  Context& cx = *context;
  if (cx.sample >= 0 && key_distance_sq(key, cx.key) < cx.margin2) {
    *sample = cx.sample;
    return Status::Ok();
  }
  const int k = options_.k;
  ParamMatch near[kMaxNeighbours + 1];
  int count = 0;
  GAIT_RETURN_IF_ERROR(
      nearest(query, std::span<ParamMatch>(near, static_cast<size_t>(k) + 1), &count));
  if (count == 0) return {StatusCode::kInternal, "ParamIndex::find: the tree returned nothing"};
  const int n = std::min(count, k);
  const size_t b = best_index(std::span<const ParamMatch>(near, static_cast<size_t>(n)));
  float lead = count > k ? near[k].distance : std::numeric_limits<float>::infinity();
  for (int i = 0; i < n; ++i)
    if (static_cast<size_t>(i) != b) lead = std::min(lead, near[i].score);
  // Half the lead, less a margin for the rounding of distances (~1e-7 of
  // their size) and of the key difference.
  float extent = std::abs(near[b].score) + std::abs(lead);
  for (float c : key) extent = std::max(extent, std::abs(c));
  const float margin = 0.5f * (lead - near[b].score) - 1e-4f * (1.0f + extent);
  cx.sample = near[b].sample;
  std::copy(key, key + 4, cx.key);
  cx.margin2 = margin > 0.0f && std::isfinite(margin) ? margin * margin : -1.0f;
  *sample = near[b].sample;
  return Status::Ok();
}

Status ParamIndex::solve(float speed, float turn_rate, float facing, Context* context,
                         ParamSolution* out) const {
  if (!out) return {StatusCode::kInvalidArgument, "ParamIndex::solve: out is null"};
  int sample = -1;
  GAIT_RETURN_IF_ERROR(find({outcome_of(speed, turn_rate, facing)}, context, &sample));
  const auto samples = asset_->samples();
  const QualitySample& q = samples[static_cast<size_t>(sample)];
  // The sample anchors a neighbourhood the bake found valid: between it and
  // a grid neighbour that qualifies too, solve for the parameters that give
  // the desired motion exactly; toward one that does not (or is unknown),
  // stay on the sample.
  const ParamBox& box = asset_->box();
  const Cycle& c = asset_->cycle();
  const float v0 = neutral_speed_;
  const float cad = q.params.cadence;
  DeformParams t = q.params;
  const float s_exact = cad > 0.0f && v0 > 0.0f ? speed / (cad * v0) : q.params.stride;
  const float turn_exact = turn_rate * c.duration() / std::max(cad, 1e-3f);
  float lo[3] = {0.0f, 0.0f, 0.0f}, hi[3] = {0.0f, 0.0f, 0.0f};  // turn, stride, facing
  // Only samples that hold the whole grid have grid neighbours; a loaded box
  // may claim more points than there are samples, or than an int holds.
  const double grid =
      1.0 * box.turn.count * box.stride.count * box.facing.count * box.cadence.count;
  if (sample < grid && grid <= static_cast<double>(samples.size())) {
    int idx = sample;
    const int ic = idx % box.cadence.count;
    idx /= box.cadence.count;
    const int ifc = idx % box.facing.count;
    idx /= box.facing.count;
    const int is = idx % box.stride.count;
    const int it = idx / box.stride.count;
    const ParamAxis* axes[3] = {&box.turn, &box.stride, &box.facing};
    const int at[3] = {it, is, ifc};
    for (int axis = 0; axis < 3; ++axis) {
      const ParamAxis& ax = *axes[axis];
      if (ax.count < 2) continue;
      const float step = (ax.max - ax.min) / (ax.count - 1);
      for (int dir : {-1, 1}) {
        int nb[3] = {at[0], at[1], at[2]};
        nb[axis] += dir;
        if (nb[axis] < 0 || nb[axis] >= ax.count) continue;
        const QualitySample& n = samples[box.grid_index(nb[0], nb[1], nb[2], ic)];
        if (!n.valid() || n.quality < options_.min_quality) continue;
        (dir < 0 ? lo[axis] : hi[axis]) = step;
      }
    }
  }
  t.turn = std::clamp(turn_exact, q.params.turn - lo[0], q.params.turn + hi[0]);
  t.stride = std::max(0.0f, std::clamp(s_exact, q.params.stride - lo[1], q.params.stride + hi[1]));
  t.facing = std::clamp(facing, q.params.facing - lo[2], q.params.facing + hi[2]);
  out->params = t;
  out->sample = sample;
  out->quality = q.quality;
  out->speed = t.stride * cad * v0;  // what these parameters give
  out->turn_rate = t.turn * cad / std::max(c.duration(), 1e-3f);
  return Status::Ok();
}

}  // namespace gait
