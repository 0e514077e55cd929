// ParamIndex: the FLANN tree against a full scan and against an independent
// reference written here (double precision, angles wrapped with remainder),
// the quality threshold and the validity filter, the quality term of the
// choice, the +-pi facing seam, every build error, non-finite queries, and
// concurrent queries from several threads.
#include "gait/runtime/param_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "synthetic_cycle.h"

namespace gait {
namespace {

constexpr int kFrames = 12;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// ---------------------------------------------------------------------------
// A small synthetic cycle (as in asset_file_test.cpp): hips and two legs of
// upper/lower/foot/toe, 12 frames, walking along +Z, each foot phase one
// circular run. The index only needs a valid asset around its samples.

Cycle make_cycle() {
  Cycle c = test::two_leg_cycle(kFrames, 30.0f);
  const Skeleton& sk = c.skeleton;
  for (int f = 0; f < kFrames; ++f) {
    std::vector<Transform> pose = sk.rest;
    const float a = static_cast<float>(kTwoPi) * static_cast<float>(f) / kFrames;
    pose[0].translation.y = 0.9f + 0.01f * std::cos(2.0f * a);
    // Thighs swing +-0.3 rad about +X in opposition; knees bend in swing.
    pose[1].rotation = glm::angleAxis(0.3f * std::sin(a), Vec3(1.0f, 0.0f, 0.0f));
    pose[5].rotation = glm::angleAxis(-0.3f * std::sin(a), Vec3(1.0f, 0.0f, 0.0f));
    pose[2].rotation = glm::angleAxis(0.2f + 0.2f * std::cos(a), Vec3(1.0f, 0.0f, 0.0f));
    pose[6].rotation = glm::angleAxis(0.2f - 0.2f * std::cos(a), Vec3(1.0f, 0.0f, 0.0f));
    c.locals.insert(c.locals.end(), pose.begin(), pose.end());
  }
  for (int f = 0; f <= kFrames; ++f) c.root.push_back({0.0f, 0.05f * static_cast<float>(f), 0.0f});
  using P = FootPhase;
  const P F = P::kFlying, L = P::kLanding, S = P::kSupporting, D = P::kDeparting;
  c.phases[static_cast<int>(Side::kRight)] = {F, F, F, L, S, S, S, S, D, F, F, F};
  c.phases[static_cast<int>(Side::kLeft)] = {S, S, D, F, F, F, F, F, L, S, S, S};
  return c;
}

// `quality` also sets the IK error the tie-break weighs: e = m (1 - q) / q
// of the IK discard threshold m, so that e / (e + m) = 1 - q (the ungraded
// quality 1 / (1 + e / m) was q).
QualitySample make_sample(Outcome o, float quality, bool valid = true) {
  QualitySample q;
  q.outcome = o;
  q.quality = quality;
  q.reason = valid ? DiscardReason::kNone : DiscardReason::kIk;
  const float m = QualitySettings{}.max_ik_error;
  q.ik_error = quality > 0.0f ? m * (1.0f - quality) / quality : 10.0f * m;
  return q;
}

std::shared_ptr<const MotionAsset> make_asset(std::vector<QualitySample> samples) {
  auto a = MotionAsset::create(make_cycle(), QualitySettings{}, ParamBox{}, std::move(samples));
  EXPECT_TRUE(a.ok()) << a.status().to_string();
  return a.ok() ? *a : nullptr;
}

// Random outcomes over (and a little beyond) what a bake produces; 15% are
// discarded (with a high quality, so only the validity check can drop them).
std::vector<QualitySample> random_samples(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> along(-1.0f, 3.0f), across(-0.8f, 0.8f),
      turn(-2.5f, 2.5f), facing(-std::numbers::pi_v<float>, std::numbers::pi_v<float>),
      q01(0.0f, 1.0f), stride(0.2f, 2.2f);
  std::vector<QualitySample> s;
  for (int i = 0; i < n; ++i) {
    const Outcome o{along(rng), across(rng), turn(rng), facing(rng)};
    const bool valid = q01(rng) >= 0.15f;
    s.push_back(make_sample(o, valid ? q01(rng) : 0.95f, valid));
    s.back().params.stride = stride(rng);
  }
  return s;
}

std::vector<ParamQuery> random_queries(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> along(-1.5f, 3.5f), across(-1.0f, 1.0f),
      turn(-3.0f, 3.0f), facing(-2.0f * std::numbers::pi_v<float>, 2.0f * std::numbers::pi_v<float>);
  std::vector<ParamQuery> q;
  for (int i = 0; i < n; ++i) q.push_back({{along(rng), across(rng), turn(rng), facing(rng)}});
  return q;
}

// The reference answer, written independently of ParamIndex: the normalized
// distance in double with the facing difference wrapped by remainder(), the
// k nearest qualifying samples by a full sort, then the lowest score.
struct Reference {
  int sample = -1;
  double distance = 0.0;
  double score = 0.0;
};

double reference_distance(const Outcome& a, const Outcome& b, const ParamIndexOptions& o) {
  const double d0 = (static_cast<double>(a.speed_along) - b.speed_along) / o.speed_unit;
  const double d1 = (static_cast<double>(a.speed_across) - b.speed_across) / o.speed_unit;
  const double d2 = (static_cast<double>(a.turn_rate) - b.turn_rate) / o.turn_rate_unit;
  const double d3 =
      std::remainder(static_cast<double>(a.facing_offset) - b.facing_offset, kTwoPi) /
      o.facing_unit;
  return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3);
}

std::vector<Reference> reference_nearest(const MotionAsset& asset, const ParamIndexOptions& o,
                                         const Outcome& q) {
  std::vector<Reference> all;
  const auto samples = asset.samples();
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!samples[i].valid() || samples[i].quality < o.min_quality) continue;
    const double d = reference_distance(q, samples[i].outcome, o);
    const double e = samples[i].ik_error, m = asset.settings().max_ik_error;
    all.push_back({static_cast<int>(i), d,
                   d + o.quality_weight * (e / (e + m)) +
                       o.stride_weight * std::abs(samples[i].params.stride - 1.0)});
  }
  std::sort(all.begin(), all.end(), [](const Reference& a, const Reference& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.sample < b.sample);
  });
  return all;
}

Reference reference_find(const MotionAsset& asset, const ParamIndexOptions& o, const Outcome& q) {
  std::vector<Reference> all = reference_nearest(asset, o, q);
  all.resize(std::min(all.size(), static_cast<size_t>(o.k)));
  return *std::min_element(all.begin(), all.end(), [](const Reference& a, const Reference& b) {
    return a.score < b.score || (a.score == b.score && a.distance < b.distance);
  });
}

std::shared_ptr<const ParamIndex> build_or_die(std::shared_ptr<const MotionAsset> asset,
                                               const ParamIndexOptions& options = {}) {
  auto r = ParamIndex::build(std::move(asset), options);
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  return r.ok() ? *r : nullptr;
}

// The sample an index built with `options` chooses for `q` (-1 when the
// build or the search fails; the failure is reported).
int sample_chosen(std::shared_ptr<const MotionAsset> asset, const ParamIndexOptions& options,
                  const ParamQuery& q) {
  const auto index = build_or_die(std::move(asset), options);
  if (index == nullptr) return -1;
  ParamMatch m;
  const Status s = index->find(q, &m);
  EXPECT_TRUE(s.ok()) << s.to_string();
  return s.ok() ? m.sample : -1;
}

// ---------------------------------------------------------------------------

TEST(ParamIndexTest, TreeEqualsBruteForceAndReferenceOver1000Queries) {
  const auto asset = make_asset(random_samples(4000, 7));
  ASSERT_NE(asset, nullptr);
  const ParamIndexOptions options;  // k = 16, quality 0.25, stride 1.5, min_quality 0
  const auto index = build_or_die(asset, options);
  ASSERT_NE(index, nullptr);
  int different_from_nearest = 0;
  for (const ParamQuery& q : random_queries(1000, 11)) {
    ParamMatch tree, brute;
    ASSERT_TRUE(index->find(q, &tree).ok());
    ASSERT_TRUE(index->find_brute_force(q, &brute).ok());
    // The same float arithmetic, so the same bits.
    EXPECT_EQ(tree.sample, brute.sample);
    EXPECT_EQ(tree.distance, brute.distance);
    EXPECT_EQ(tree.score, brute.score);
    const Reference ref = reference_find(*asset, options, q.desired);
    EXPECT_EQ(tree.sample, ref.sample);
    EXPECT_NEAR(tree.distance, ref.distance, 1e-4 * (1.0 + ref.distance));
    EXPECT_NEAR(tree.score, ref.score, 1e-4 * (1.0 + ref.score));
    different_from_nearest +=
        tree.sample != reference_nearest(*asset, options, q.desired).front().sample;
  }
  // The quality term does choose among the k (not always the nearest).
  EXPECT_GT(different_from_nearest, 0);
}

TEST(ParamIndexTest, ExactNearestNeighbourWithoutQualityTerm) {
  const auto asset = make_asset(random_samples(3000, 3));
  ASSERT_NE(asset, nullptr);
  ParamIndexOptions options;
  options.k = 1;
  options.quality_weight = 0.0f;
  options.min_quality = 0.0f;
  const auto index = build_or_die(asset, options);
  ASSERT_NE(index, nullptr);
  for (const ParamQuery& q : random_queries(1000, 5)) {
    ParamMatch tree;
    ASSERT_TRUE(index->find(q, &tree).ok());
    const Reference ref = reference_nearest(*asset, options, q.desired).front();
    EXPECT_EQ(tree.sample, ref.sample);
    EXPECT_NEAR(tree.distance, ref.distance, 1e-4 * (1.0 + ref.distance));
  }
}

TEST(ParamIndexTest, NearestListsTheKNearestInOrder) {
  const auto asset = make_asset(random_samples(2000, 21));
  ASSERT_NE(asset, nullptr);
  const auto index = build_or_die(asset);
  ASSERT_NE(index, nullptr);
  // Larger than k and than kMaxNeighbours: nearest() is not limited by either.
  std::vector<ParamMatch> out(100);
  for (const ParamQuery& q : random_queries(200, 22)) {
    int count = -1;
    ASSERT_TRUE(index->nearest(q, out, &count).ok());
    ASSERT_EQ(count, 100);
    const std::vector<Reference> ref = reference_nearest(*asset, index->options(), q.desired);
    for (int i = 0; i < count; ++i) {
      EXPECT_EQ(out[i].sample, ref[i].sample) << "rank " << i;
      EXPECT_NEAR(out[i].distance, ref[i].distance, 1e-4 * (1.0 + ref[i].distance));
      if (i > 0) {
        EXPECT_LE(out[i - 1].distance, out[i].distance);
      }
    }
  }
  int count = -1;
  ASSERT_TRUE(index->nearest(random_queries(1, 1)[0], std::span<ParamMatch>(), &count).ok());
  EXPECT_EQ(count, 0);
  // More room than points: every point, once.
  std::vector<ParamMatch> all(static_cast<size_t>(index->size()) + 10);
  ASSERT_TRUE(index->nearest(random_queries(1, 2)[0], all, &count).ok());
  ASSERT_EQ(count, index->size());
  std::vector<int> seen;
  for (int i = 0; i < count; ++i) seen.push_back(all[i].sample);
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
}

TEST(ParamIndexTest, SamplesBelowMinQualityAreNeverReturned) {
  // A low-quality sample exactly at each query; a good one farther away.
  std::vector<QualitySample> s;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<ParamQuery> queries;
  for (int i = 0; i < 300; ++i) {
    const Outcome o{1.0f + u(rng), 0.3f * u(rng), u(rng), 2.0f * u(rng)};
    queries.push_back({o});
    s.push_back(make_sample(o, 0.69f));  // just below the threshold
    Outcome far = o;
    far.speed_along += 0.3f;
    s.push_back(make_sample(far, 0.7f));  // exactly the threshold: kept
  }
  const auto asset = make_asset(s);
  ASSERT_NE(asset, nullptr);
  ParamIndexOptions options;
  options.min_quality = 0.7f;
  const auto index = build_or_die(asset, options);
  ASSERT_NE(index, nullptr);
  EXPECT_EQ(index->size(), 300);
  for (const ParamQuery& q : queries) {
    ParamMatch m;
    ASSERT_TRUE(index->find(q, &m).ok());
    ASSERT_GE(m.sample, 0);
    EXPECT_GE(asset->samples()[m.sample].quality, 0.7f);
    EXPECT_GT(m.distance, 0.0f);  // never the low-quality sample at the query
  }
  // With the threshold lowered, the samples at the queries come back.
  options.min_quality = 0.6f;
  const auto lower = build_or_die(asset, options);
  ASSERT_NE(lower, nullptr);
  ParamMatch m;
  ASSERT_TRUE(lower->find(queries[0], &m).ok());
  EXPECT_EQ(m.sample, 0);
  EXPECT_EQ(m.distance, 0.0f);
}

TEST(ParamIndexTest, InvalidSamplesAreNeverReturned) {
  // Discarded samples with quality 1 exactly at the queries; a valid sample of
  // modest quality farther away. Quality alone would keep the discarded ones.
  std::vector<QualitySample> s;
  std::vector<ParamQuery> queries;
  for (int i = 0; i < 50; ++i) {
    const Outcome o{0.05f * i, 0.0f, 0.0f, 0.0f};
    queries.push_back({o});
    s.push_back(make_sample(o, 1.0f, /*valid=*/false));
  }
  s.push_back(make_sample({5.0f, 0.0f, 0.0f, 0.0f}, 0.6f));
  const auto asset = make_asset(s);
  ASSERT_NE(asset, nullptr);
  const auto index = build_or_die(asset);
  ASSERT_NE(index, nullptr);
  EXPECT_EQ(index->size(), 1);
  for (const ParamQuery& q : queries) {
    ParamMatch tree, brute;
    ASSERT_TRUE(index->find(q, &tree).ok());
    ASSERT_TRUE(index->find_brute_force(q, &brute).ok());
    EXPECT_EQ(tree.sample, 50);
    EXPECT_EQ(brute.sample, 50);
  }
}

TEST(ParamIndexTest, IkTermBreaksTiesTowardTheSmallerIkError) {
  // Two samples 0.1 m/s either side of the query (0.4 units each).
  auto pick = [](float q_slow, float q_fast) {
    const auto asset = make_asset({make_sample({0.9f, 0.0f, 0.0f, 0.0f}, q_slow),
                                   make_sample({1.1f, 0.0f, 0.0f, 0.0f}, q_fast),
                                   make_sample({2.5f, 0.0f, 0.0f, 0.0f}, 1.0f)});
    const auto index = build_or_die(asset);
    ParamMatch m;
    EXPECT_TRUE(index && index->find({{1.0f, 0.0f, 0.0f, 0.0f}}, &m).ok());
    return m;
  };
  const ParamMatch a = pick(0.6f, 0.9f);
  EXPECT_EQ(a.sample, 1);
  EXPECT_NEAR(a.distance, 0.4f, 1e-5f);
  EXPECT_NEAR(a.score, 0.4f + ParamIndexOptions{}.quality_weight * (1.0f - 0.9f), 1e-5f);
  EXPECT_EQ(pick(0.9f, 0.6f).sample, 0);  // not the index order
}

TEST(ParamIndexTest, IkTermChoosesOnlyAmongTheK) {
  // Nearer sample 0 (0.2 units, q 0.5: score 0.325) against farther sample 1
  // (0.25 units, q 1: score 0.25).
  const auto asset = make_asset({make_sample({1.05f, 0.0f, 0.0f, 0.0f}, 0.5f),
                                 make_sample({0.9375f, 0.0f, 0.0f, 0.0f}, 1.0f)});
  ASSERT_NE(asset, nullptr);
  const ParamQuery q{{1.0f, 0.0f, 0.0f, 0.0f}};
  EXPECT_EQ(sample_chosen(asset, {}, q), 1);
  ParamIndexOptions nearest_only;
  nearest_only.k = 1;
  EXPECT_EQ(sample_chosen(asset, nearest_only, q), 0);
  ParamIndexOptions no_weight;
  no_weight.quality_weight = 0.0f;
  EXPECT_EQ(sample_chosen(asset, no_weight, q), 0);
}

TEST(ParamIndexTest, GradedQualityIsTheThresholdNotTheTieBreak) {
  // Nearer sample 0 (0.2 units, quality 0.2) against farther sample 1 (0.25
  // units, quality 1), neither with an IK error: the nearer wins; a min
  // quality above 0.2 leaves only sample 1.
  std::vector<QualitySample> samples = {make_sample({1.05f, 0.0f, 0.0f, 0.0f}, 0.2f),
                                        make_sample({0.9375f, 0.0f, 0.0f, 0.0f}, 1.0f)};
  samples[0].ik_error = 0.0f;
  const auto asset = make_asset(samples);
  ASSERT_NE(asset, nullptr);
  const ParamQuery q{{1.0f, 0.0f, 0.0f, 0.0f}};
  EXPECT_EQ(sample_chosen(asset, {}, q), 0);
  ParamIndexOptions strict;
  strict.min_quality = 0.5f;
  EXPECT_EQ(sample_chosen(asset, strict, q), 1);
}

// Two samples that do the same (same outcome, same quality): the one with
// the source's stride wins by default; without the stride term the tie goes
// to the lower sample index. A slightly nearer stretched sample still loses
// while its distance advantage is under stride_weight * |stride - 1|.
TEST(ParamIndexTest, StrideTermPrefersTheSourceStride) {
  std::vector<QualitySample> samples = {make_sample({1.20f, 0.0f, 0.0f, 0.0f}, 1.0f),
                                        make_sample({1.25f, 0.0f, 0.0f, 0.0f}, 1.0f),
                                        make_sample({1.25f, 0.0f, 0.0f, 0.0f}, 1.0f)};
  samples[0].params.stride = 0.8f;  // 0.05 m/s nearer the query: 0.2 key units
  samples[1].params.stride = 1.3f;
  samples[2].params.stride = 1.0f;
  const auto asset = make_asset(samples);
  ASSERT_NE(asset, nullptr);
  const ParamQuery q{{1.2f, 0.0f, 0.0f, 0.0f}};
  ParamMatch m;
  const auto preferring = build_or_die(asset);
  ASSERT_NE(preferring, nullptr);
  ASSERT_TRUE(preferring->find(q, &m).ok());
  EXPECT_EQ(m.sample, 2);
  EXPECT_NEAR(m.score, m.distance, 1e-6f);  // stride 1, quality 1: no preference term
  ParamIndexOptions no_stride;
  no_stride.stride_weight = 0.0f;
  const auto plain = build_or_die(asset, no_stride);
  ASSERT_NE(plain, nullptr);
  ASSERT_TRUE(plain->find(q, &m).ok());
  EXPECT_EQ(m.sample, 0);  // the nearest
  ParamIndexOptions weak;
  weak.stride_weight = 0.5f;  // 0.5 * 0.2 = 0.1 < 0.2: distance wins
  EXPECT_EQ(sample_chosen(asset, weak, q), 0);
  // Between the two equidistant ones, without the stride term: the lower index.
  const ParamQuery far{{1.25f, 0.0f, 0.0f, 0.0f}};
  ASSERT_TRUE(plain->find(far, &m).ok());
  EXPECT_EQ(m.sample, 1);
  ASSERT_TRUE(preferring->find(far, &m).ok());
  EXPECT_EQ(m.sample, 2);
}

// Slow walks where a faster ask walks faster than asked: a short-stride
// walk at 0.2 m/s, then nothing valid until the source's stride from
// 0.5 m/s up (every 0.02 m/s), which the stride term prefers from 0.3 m/s
// on. The slowest walk is where every ask over the next 0.05 m/s is met,
// not the first speed met: asked 0.3 m/s, a character would walk 0.5.
TEST(ParamIndexTest, NoAskJustAboveTheSlowestWalkWalksFaster) {
  const float own = 0.05f * 30.0f;  // make_cycle(): 5 cm a frame at 30 fps
  struct Walk {
    float speed, stride;
  };
  std::vector<Walk> walks = {{0.2f, 0.3f}};
  for (int i = 0; i <= 15; ++i) walks.push_back({0.5f + 0.02f * static_cast<float>(i), 1.0f});
  std::vector<QualitySample> samples;
  for (const Walk w : walks) {
    samples.push_back(make_sample({w.speed, 0.0f, 0.0f, 0.0f}, 1.0f));
    samples.back().params.stride = w.stride;
    samples.back().params.cadence = w.speed / (w.stride * own);
  }
  const auto index = build_or_die(make_asset(samples));
  ASSERT_NE(index, nullptr);
  const float slowest = index->slowest_walk();
  EXPECT_GE(slowest, 0.3f);
  EXPECT_LE(slowest, 0.5f);
  ParamIndex::Context ctx;
  int checked = 0;
  for (float asked = slowest; asked <= slowest + ParamIndex::kSlowestWalkRun + 1e-4f;
       asked += 0.01f, ++checked) {
    ParamSolution sol;
    ASSERT_TRUE(index->solve(asked, 0.0f, 0.0f, &ctx, &sol).ok());
    EXPECT_LE(sol.speed, asked + ParamIndex::kSlowestWalkTolerance + 0.02f * asked)
        << "asked " << asked;
  }
  EXPECT_GE(checked, 5);
  // And below it, asked 0.3, it would walk faster: the floor is needed.
  ParamSolution sol;
  ASSERT_TRUE(index->solve(0.3f, 0.0f, 0.0f, &ctx, &sol).ok());
  EXPECT_GT(sol.speed, 0.3f + ParamIndex::kSlowestWalkTolerance + 0.02f * 0.3f);
}

// 200 samples with facings in [-2.5, 2.5] rad (at least 0.6 rad from the
// seam) and speeds around 1 m/s: enough points for several tree leaves, so
// the tree search itself has to cross the seam. The seam samples follow.
std::vector<QualitySample> seam_fillers() {
  std::mt19937 rng(81);
  std::uniform_real_distribution<float> facing(-2.5f, 2.5f), along(0.5f, 1.5f);
  std::vector<QualitySample> s;
  for (int i = 0; i < 200; ++i) s.push_back(make_sample({along(rng), 0.0f, 0.0f, facing(rng)}, 1.0f));
  return s;
}

TEST(ParamIndexTest, FacingNearPlusAndMinusPiAreNeighbours) {
  std::vector<QualitySample> s = seam_fillers();
  const int plus = static_cast<int>(s.size());
  s.push_back(make_sample({1.0f, 0.0f, 0.0f, 3.10f}, 1.0f));
  const int minus = static_cast<int>(s.size());
  s.push_back(make_sample({1.0f, 0.0f, 0.0f, -2.9f}, 1.0f));
  const auto asset = make_asset(s);
  ASSERT_NE(asset, nullptr);
  for (int k : {1, 8}) {
    ParamIndexOptions options;
    options.k = k;
    const auto index = build_or_die(asset, options);
    ASSERT_NE(index, nullptr);
    // -3.10 is 2 pi - 6.20 = 0.0832 rad from +3.10 the short way round,
    // closer than -2.9 (0.2 rad) on its own side.
    const double expected = (kTwoPi - 6.2) / 0.35;
    for (float query_facing : {-3.10f, -3.10f + static_cast<float>(3.0 * kTwoPi),
                               -3.10f - static_cast<float>(kTwoPi)}) {
      const ParamQuery q{{1.0f, 0.0f, 0.0f, query_facing}};
      ParamMatch tree, brute;
      ASSERT_TRUE(index->find(q, &tree).ok());
      ASSERT_TRUE(index->find_brute_force(q, &brute).ok());
      EXPECT_EQ(tree.sample, plus) << "k " << k << " query facing " << query_facing;
      EXPECT_EQ(brute.sample, plus);
      EXPECT_NEAR(tree.distance, expected, 1e-4) << "query facing " << query_facing;
    }
    // At pi itself, +3.10 and -2.9 are the two nearest, in that order.
    ParamMatch two[2];
    int count = 0;
    ASSERT_TRUE(
        index->nearest({{1.0f, 0.0f, 0.0f, std::numbers::pi_v<float>}}, two, &count).ok());
    ASSERT_EQ(count, 2);
    EXPECT_EQ(two[0].sample, plus);
    EXPECT_EQ(two[1].sample, minus);
    EXPECT_NEAR(two[1].distance, (kTwoPi / 2 - 2.9) / 0.35, 1e-4);
  }
}

TEST(ParamIndexTest, FacingSeamMirrored) {
  // The same with the sample at -3.10 and the query at +3.10 (the second
  // search runs the other way across the seam).
  std::vector<QualitySample> s = seam_fillers();
  const int seam = static_cast<int>(s.size());
  s.push_back(make_sample({1.0f, 0.0f, 0.0f, -3.10f}, 1.0f));
  s.push_back(make_sample({1.0f, 0.0f, 0.0f, 2.9f}, 1.0f));
  const auto asset = make_asset(s);
  ASSERT_NE(asset, nullptr);
  ParamIndexOptions options;
  options.k = 1;
  const auto index = build_or_die(asset, options);
  ASSERT_NE(index, nullptr);
  ParamMatch m;
  ASSERT_TRUE(index->find({{1.0f, 0.0f, 0.0f, 3.10f}}, &m).ok());
  EXPECT_EQ(m.sample, seam);
  EXPECT_NEAR(m.distance, (kTwoPi - 6.2) / 0.35, 1e-4);
}

TEST(ParamIndexTest, SampleFacingOutsidePlusMinusPiIsWrapped) {
  // A facing of 5 rad is -1.283 rad.
  const auto asset = make_asset({make_sample({1.0f, 0.0f, 0.0f, 5.0f}, 1.0f),
                                 make_sample({1.0f, 0.0f, 0.0f, -0.5f}, 1.0f)});
  ASSERT_NE(asset, nullptr);
  const auto index = build_or_die(asset);
  ASSERT_NE(index, nullptr);
  ParamMatch m;
  ASSERT_TRUE(index->find({{1.0f, 0.0f, 0.0f, static_cast<float>(5.0 - kTwoPi)}}, &m).ok());
  EXPECT_EQ(m.sample, 0);
  EXPECT_NEAR(m.distance, 0.0f, 1e-5f);
}

TEST(ParamIndexTest, QueriesNearTheSeamMatchTheReference) {
  const auto asset = make_asset(random_samples(3000, 31));
  ASSERT_NE(asset, nullptr);
  const auto index = build_or_die(asset);
  ASSERT_NE(index, nullptr);
  std::mt19937 rng(32);
  std::uniform_real_distribution<float> near_pi(2.8f, std::numbers::pi_v<float>), sign(-1.0f, 1.0f);
  std::vector<ParamQuery> queries = random_queries(500, 33);
  for (ParamQuery& q : queries) q.desired.facing_offset = near_pi(rng) * (sign(rng) < 0 ? -1 : 1);
  for (const ParamQuery& q : queries) {
    ParamMatch tree;
    ASSERT_TRUE(index->find(q, &tree).ok());
    const Reference ref = reference_find(*asset, index->options(), q.desired);
    EXPECT_EQ(tree.sample, ref.sample) << "query facing " << q.desired.facing_offset;
  }
}

TEST(ParamIndexTest, HugeFiniteQueryStillAnswers) {
  const auto asset = make_asset(random_samples(500, 41));
  ASSERT_NE(asset, nullptr);
  const auto index = build_or_die(asset);
  ASSERT_NE(index, nullptr);
  const ParamQuery q{{1e30f, -1e30f, 3e38f, 1e30f}};
  ParamMatch tree, brute;
  ASSERT_TRUE(index->find(q, &tree).ok());
  ASSERT_TRUE(index->find_brute_force(q, &brute).ok());
  EXPECT_GE(tree.sample, 0);
  EXPECT_EQ(tree.sample, brute.sample);
  EXPECT_TRUE(std::isfinite(tree.score));
}

TEST(ParamIndexTest, ConcurrentFindMatchesSingleThreaded) {
  const auto asset = make_asset(random_samples(4000, 51));
  ASSERT_NE(asset, nullptr);
  const auto index = build_or_die(asset);
  ASSERT_NE(index, nullptr);
  const std::vector<ParamQuery> queries = random_queries(1000, 52);
  std::vector<ParamMatch> single(queries.size());
  for (size_t i = 0; i < queries.size(); ++i) ASSERT_TRUE(index->find(queries[i], &single[i]).ok());
  constexpr int kThreads = 4;
  std::vector<std::vector<ParamMatch>> got(kThreads, std::vector<ParamMatch>(queries.size()));
  std::vector<int> failures(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      // Each thread walks the queries from a different start, several times,
      // so the threads are in different parts of the tree at once.
      for (int pass = 0; pass < 3; ++pass)
        for (size_t j = 0; j < queries.size(); ++j) {
          const size_t i = (j + static_cast<size_t>(t) * 250) % queries.size();
          failures[t] += !index->find(queries[i], &got[t][i]).ok();
        }
    });
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(failures[t], 0);
    for (size_t i = 0; i < queries.size(); ++i) {
      EXPECT_EQ(got[t][i].sample, single[i].sample) << "thread " << t << " query " << i;
      EXPECT_EQ(got[t][i].score, single[i].score);
    }
  }
}

// --- queries that are refused -------------------------------------------------

class ParamIndexQueryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    asset_ = make_asset(random_samples(200, 61));
    ASSERT_NE(asset_, nullptr);
    index_ = build_or_die(asset_);
    ASSERT_NE(index_, nullptr);
  }
  // Every query entry point refuses the query and leaves the output alone.
  void expect_refused(const ParamQuery& q) {
    ParamMatch m;
    m.sample = 12345;
    EXPECT_EQ(index_->find(q, &m).code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(index_->find_brute_force(q, &m).code(), StatusCode::kInvalidArgument);
    ParamMatch out[4];
    int count = 7;
    const Status s = index_->nearest(q, out, &count);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find("non-finite"), std::string::npos) << s.message();
    EXPECT_EQ(m.sample, 12345);
  }
  std::shared_ptr<const MotionAsset> asset_;
  std::shared_ptr<const ParamIndex> index_;
};

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST_F(ParamIndexQueryTest, NaNSpeedAlong) { expect_refused({{kNaN, 0.0f, 0.0f, 0.0f}}); }
TEST_F(ParamIndexQueryTest, InfiniteSpeedAcross) { expect_refused({{1.0f, kInf, 0.0f, 0.0f}}); }
TEST_F(ParamIndexQueryTest, NaNTurnRate) { expect_refused({{1.0f, 0.0f, kNaN, 0.0f}}); }
TEST_F(ParamIndexQueryTest, InfiniteFacing) { expect_refused({{1.0f, 0.0f, 0.0f, -kInf}}); }

TEST_F(ParamIndexQueryTest, NullOutputs) {
  const ParamQuery q{{1.0f, 0.0f, 0.0f, 0.0f}};
  EXPECT_EQ(index_->find(q, nullptr).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(index_->find_brute_force(q, nullptr).code(), StatusCode::kInvalidArgument);
  ParamMatch out[2];
  EXPECT_EQ(index_->nearest(q, out, nullptr).code(), StatusCode::kInvalidArgument);
}

// --- build errors -------------------------------------------------------------

std::shared_ptr<const MotionAsset> small_asset() {
  return make_asset({make_sample({1.0f, 0.0f, 0.0f, 0.0f}, 0.8f),
                     make_sample({1.5f, 0.0f, 0.0f, 0.0f}, 0.9f)});
}

void expect_out_of_range(const ParamIndexOptions& options, const std::string& field) {
  const auto r = ParamIndex::build(small_asset(), options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kOutOfRange);
  EXPECT_NE(r.status().message().find(field), std::string::npos) << r.status().message();
}

TEST(ParamIndexBuildTest, NullAsset) {
  const auto r = ParamIndex::build(nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("null"), std::string::npos);
}

TEST(ParamIndexBuildTest, DefaultsAndLimitsAreAccepted) {
  ParamIndexOptions o;
  EXPECT_TRUE(ParamIndex::build(small_asset(), o).ok());
  o.k = 1;
  o.min_quality = 0.0f;
  o.quality_weight = 0.0f;
  EXPECT_TRUE(ParamIndex::build(small_asset(), o).ok());
  o.k = ParamIndex::kMaxNeighbours;  // more than the 2 samples: find() still answers
  o.min_quality = 0.8f;
  const auto r = ParamIndex::build(small_asset(), o);
  ASSERT_TRUE(r.ok());
  ParamMatch m;
  ASSERT_TRUE((*r)->find({{1.4f, 0.0f, 0.0f, 0.0f}}, &m).ok());
  EXPECT_EQ(m.sample, 1);
}

TEST(ParamIndexBuildTest, KZero) {
  ParamIndexOptions o;
  o.k = 0;
  expect_out_of_range(o, "k ");
}

TEST(ParamIndexBuildTest, KAboveMax) {
  ParamIndexOptions o;
  o.k = ParamIndex::kMaxNeighbours + 1;
  expect_out_of_range(o, "k ");
}

TEST(ParamIndexBuildTest, MinQualityNegative) {
  ParamIndexOptions o;
  o.min_quality = -0.1f;
  expect_out_of_range(o, "min_quality");
}

TEST(ParamIndexBuildTest, MinQualityAboveOne) {
  ParamIndexOptions o;
  o.min_quality = 1.5f;
  expect_out_of_range(o, "min_quality");
}

TEST(ParamIndexBuildTest, MinQualityNaN) {
  ParamIndexOptions o;
  o.min_quality = kNaN;
  expect_out_of_range(o, "min_quality");
}

TEST(ParamIndexBuildTest, QualityWeightNegative) {
  ParamIndexOptions o;
  o.quality_weight = -0.25f;
  expect_out_of_range(o, "quality_weight");
}

TEST(ParamIndexBuildTest, StrideWeightNegativeOrNaN) {
  ParamIndexOptions o;
  o.stride_weight = -1.0f;
  expect_out_of_range(o, "stride_weight");
  o.stride_weight = kNaN;
  expect_out_of_range(o, "stride_weight");
}

TEST(ParamIndexBuildTest, SpeedUnitZero) {
  ParamIndexOptions o;
  o.speed_unit = 0.0f;
  expect_out_of_range(o, "speed_unit");
}

TEST(ParamIndexBuildTest, TurnRateUnitNegative) {
  ParamIndexOptions o;
  o.turn_rate_unit = -0.5f;
  expect_out_of_range(o, "turn_rate_unit");
}

TEST(ParamIndexBuildTest, FacingUnitNaN) {
  ParamIndexOptions o;
  o.facing_unit = kNaN;
  expect_out_of_range(o, "facing_unit");
}

TEST(ParamIndexBuildTest, FacingUnitInfinite) {
  ParamIndexOptions o;
  o.facing_unit = kInf;
  expect_out_of_range(o, "facing_unit");
}

TEST(ParamIndexBuildTest, NoQualifyingSampleSaysHowManyWereValid) {
  // 6 samples: 4 discarded, 2 valid but below the threshold.
  std::vector<QualitySample> s;
  for (int i = 0; i < 4; ++i) s.push_back(make_sample({0.1f * i, 0.0f, 0.0f, 0.0f}, 0.0f, false));
  s.push_back(make_sample({1.0f, 0.0f, 0.0f, 0.0f}, 0.3f));
  s.push_back(make_sample({1.2f, 0.0f, 0.0f, 0.0f}, 0.4f));
  ParamIndexOptions o;
  o.min_quality = 0.5f;
  const auto r = ParamIndex::build(make_asset(s), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  const std::string& msg = r.status().message();
  EXPECT_NE(msg.find("6 samples"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2 valid"), std::string::npos) << msg;
  EXPECT_NE(msg.find("min_quality"), std::string::npos) << msg;
}

TEST(ParamIndexBuildTest, NoSamplesAtAll) {
  const auto r = ParamIndex::build(make_asset({}));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("0 samples, 0 valid"), std::string::npos)
      << r.status().message();
}

TEST(ParamIndexBuildTest, KeepsTheAssetAndMapsPointsToSamples) {
  const auto asset = make_asset(random_samples(300, 71));
  ASSERT_NE(asset, nullptr);
  const auto index = build_or_die(asset);
  ASSERT_NE(index, nullptr);
  EXPECT_EQ(&index->asset(), asset.get());
  EXPECT_EQ(index->asset_ptr(), asset);
  int qualifying = 0;
  const float min_quality = ParamIndexOptions{}.min_quality;
  for (const QualitySample& s : asset->samples())
    qualifying += s.valid() && s.quality >= min_quality;
  ASSERT_EQ(index->size(), qualifying);
  for (int i = 0; i < index->size(); ++i) {
    const QualitySample& s = asset->samples()[index->sample_of(i)];
    EXPECT_TRUE(s.valid());
    EXPECT_GE(s.quality, min_quality);
    if (i > 0) {
      EXPECT_LT(index->sample_of(i - 1), index->sample_of(i));
    }
  }
}

// ---------------------------------------------------------------------------
// find() through a Context: the frame-coherence cache gives find()'s answer.

TEST(ParamIndexContextTest, GivesFindsAnswerAlongASlowlyMovingQuery) {
  auto asset = make_asset(random_samples(3000, 11));
  ASSERT_TRUE(asset);
  auto index = ParamIndex::build(asset);
  ASSERT_TRUE(index.ok());
  ParamIndex::Context cx;
  // A query that drifts by small steps (as a controller's does), with a jump
  // now and then; every answer must be find()'s.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> step(-0.01f, 0.01f), jump(-2.0f, 2.0f), u(0.0f, 1.0f);
  Outcome o{1.0f, 0.0f, 0.0f, 0.0f};
  int reused = 0;
  for (int i = 0; i < 4000; ++i) {
    if (u(rng) < 0.01f) {
      o = {1.0f + jump(rng), 0.3f * jump(rng), jump(rng), 1.5f * jump(rng)};
    } else {
      o.speed_along += step(rng);
      o.speed_across += step(rng);
      o.turn_rate += step(rng);
      o.facing_offset += step(rng);
    }
    const ParamIndex::Context before = cx;
    int got = -1;
    ASSERT_TRUE((*index)->find({o}, &cx, &got).ok());
    ParamMatch want;
    ASSERT_TRUE((*index)->find({o}, &want).ok());
    ASSERT_EQ(got, want.sample) << "query " << i;
    reused += std::equal(before.key, before.key + 4, cx.key) && before.sample == cx.sample &&
              before.sample >= 0;
  }
  // The cache must have answered a good share of these without a search.
  EXPECT_GT(reused, 1000);
}

TEST(ParamIndexContextTest, AcrossTheFacingSeam) {
  auto asset = make_asset(random_samples(2000, 3));
  ASSERT_TRUE(asset);
  auto index = ParamIndex::build(asset);
  ASSERT_TRUE(index.ok());
  ParamIndex::Context cx;
  const float pi = std::numbers::pi_v<float>;
  for (int i = 0; i <= 400; ++i) {
    const Outcome o{0.8f, 0.0f, 0.2f, pi - 0.02f + 0.0001f * i};  // crosses +pi
    int got = -1;
    ASSERT_TRUE((*index)->find({o}, &cx, &got).ok());
    ParamMatch want;
    ASSERT_TRUE((*index)->find({o}, &want).ok());
    ASSERT_EQ(got, want.sample) << "step " << i;
  }
}

TEST(ParamIndexContextTest, ErrorsLeaveTheContextAlone) {
  auto asset = make_asset(random_samples(200, 9));
  ASSERT_TRUE(asset);
  auto index = ParamIndex::build(asset);
  ASSERT_TRUE(index.ok());
  ParamIndex::Context cx;
  int got = -1;
  ASSERT_TRUE((*index)->find({{1.0f, 0.0f, 0.0f, 0.0f}}, &cx, &got).ok());
  const ParamIndex::Context kept = cx;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ((*index)->find({{nan, 0.0f, 0.0f, 0.0f}}, &cx, &got).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ((*index)->find({{1.0f, 0.0f, 0.0f, 0.0f}}, nullptr, &got).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ((*index)->find({{1.0f, 0.0f, 0.0f, 0.0f}}, &cx, nullptr).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(cx.sample, kept.sample);
  EXPECT_TRUE(std::equal(kept.key, kept.key + 4, cx.key));
  ParamSolution sol;
  EXPECT_EQ((*index)->solve(1.0f, 0.0f, 0.0f, &cx, nullptr).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ((*index)->solve(nan, 0.0f, 0.0f, &cx, &sol).code(), StatusCode::kInvalidArgument);
}

TEST(ParamIndexOutcomeTest, SplitsTheSpeedAlongAndAcrossTheFacing) {
  const Outcome ahead = outcome_of(1.2f, 0.3f, 0.0f);
  EXPECT_FLOAT_EQ(ahead.speed_along, 1.2f);
  EXPECT_FLOAT_EQ(ahead.speed_across, 0.0f);
  EXPECT_FLOAT_EQ(ahead.turn_rate, 0.3f);
  // Facing 90 degrees left of the travel: the body walks to its right.
  const Outcome side = outcome_of(1.0f, 0.0f, std::numbers::pi_v<float> / 2);
  EXPECT_NEAR(side.speed_along, 0.0f, 1e-6f);
  EXPECT_FLOAT_EQ(side.speed_across, -1.0f);
  EXPECT_FLOAT_EQ(side.facing_offset, std::numbers::pi_v<float> / 2);
}

}  // namespace
}  // namespace gait
