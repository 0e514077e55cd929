#include "gait/offline/bake.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "gait/runtime/quality.h"

namespace gait {
namespace {

// Evaluates params[i] into out[i] on `threads` threads; reports progress from
// the calling thread (done_before + done of `total`; the final report only
// when `last`, so that one progress bar reaches its end once). A thread the
// OS refuses to start stops the others and is returned as kIoError.
Status evaluate_all(const MotionAsset& prepared, const std::vector<DeformParams>& params,
                    std::vector<QualitySample>* out, int threads, int done_before, int total,
                    bool last, const std::function<void(int, int)>& progress) {
  out->resize(params.size());
  std::atomic<size_t> next{0};
  std::atomic<size_t> done{0};
  constexpr size_t kChunk = 64;
  auto work = [&] {
    for (;;) {
      const size_t begin = next.fetch_add(kChunk);
      if (begin >= params.size()) return;
      const size_t end = std::min(params.size(), begin + kChunk);
      for (size_t i = begin; i < end; ++i) (*out)[i] = evaluate_quality(prepared, params[i]);
      done.fetch_add(end - begin);
    }
  };
  std::vector<std::thread> pool;
  // With a progress callback the caller's thread only reports; one more
  // worker takes its place.
  const int workers = progress ? threads : threads - 1;
  Status started = Status::Ok();
  for (int t = 0; t < workers; ++t) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error& e) {
      started = {StatusCode::kIoError, "bake: the OS refused to start worker thread " +
                                           std::to_string(t + 1) + " of " +
                                           std::to_string(workers) + " (" + e.what() +
                                           "); ask for fewer threads"};
      next.store(params.size());  // the running ones stop after their chunk
      break;
    }
  }
  if (started.ok()) {
    if (!progress) {
      work();
    } else {
      while (done.load() < params.size()) {
        progress(done_before + static_cast<int>(done.load()), total);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
  }
  for (auto& t : pool) t.join();
  if (!started.ok()) return started;
  if (progress && last) progress(done_before + static_cast<int>(params.size()), total);
  return Status::Ok();
}

bool same_validity(const QualitySample& a, const QualitySample& b) {
  return a.valid() == b.valid();
}

}  // namespace

// The samples of `box` on one prepared cycle: the grid, then the
// refinement near the valid boundary. Progress is reported as part of one
// bar: `done_before` samples before these, and `after` more to come after
// them (known in advance: the next pass's grid); the bar's end is reported
// only when `last`.
static Status sample_box(const MotionAsset& rig, const ParamBox& box, int threads,
                  const std::function<void(int, int)>& progress, int done_before, int after,
                  bool last, std::vector<QualitySample>* out, int* refined_out) {
  std::function<void(int, int)> report;
  if (progress)
    report = [&](int done, int total) { progress(done_before + done, done_before + total + after); };
  // 1. The grid, cadence fastest (ParamBox::grid_index).
  std::vector<DeformParams> params;
  params.reserve(box.grid_count());
  for (int it = 0; it < box.turn.count; ++it)
    for (int is = 0; is < box.stride.count; ++is)
      for (int ifc = 0; ifc < box.facing.count; ++ifc)
        for (int ic = 0; ic < box.cadence.count; ++ic)
          params.push_back({box.turn.value(it), box.stride.value(is), box.facing.value(ifc),
                            box.cadence.value(ic)});
  const int grid = static_cast<int>(params.size());
  std::vector<QualitySample> samples;
  GAIT_RETURN_IF_ERROR(evaluate_all(rig, params, &samples, threads, 0, grid,
                                    /*last=*/last && box.refine_levels <= 0, report));

  // 2. Refinement: bisect between grid neighbours (along turn, stride and
  // facing) whose validity differs, `refine_levels` times, keeping the half
  // that still straddles the boundary.
  struct Edge {
    DeformParams valid_side, invalid_side;
  };
  std::vector<Edge> edges;
  if (box.refine_levels > 0) {
    const int counts[3] = {box.turn.count, box.stride.count, box.facing.count};
    for (int it = 0; it < box.turn.count; ++it)
      for (int is = 0; is < box.stride.count; ++is)
        for (int ifc = 0; ifc < box.facing.count; ++ifc)
          for (int ic = 0; ic < box.cadence.count; ++ic) {
            const int idx[3] = {it, is, ifc};
            for (int axis = 0; axis < 3; ++axis) {
              if (idx[axis] + 1 >= counts[axis]) continue;
              int nb[3] = {it, is, ifc};
              ++nb[axis];
              const QualitySample& a = samples[box.grid_index(it, is, ifc, ic)];
              const QualitySample& b = samples[box.grid_index(nb[0], nb[1], nb[2], ic)];
              if (same_validity(a, b)) continue;
              edges.push_back(a.valid() ? Edge{a.params, b.params} : Edge{b.params, a.params});
            }
          }
  }
  auto mid = [](const DeformParams& a, const DeformParams& b) {
    return DeformParams{0.5f * (a.turn + b.turn), 0.5f * (a.stride + b.stride),
                        0.5f * (a.facing + b.facing), 0.5f * (a.cadence + b.cadence)};
  };
  int refined = 0;
  // Every level evaluates one midpoint per edge: the whole bake's total is
  // known now, and the one progress bar goes on to it.
  const int total = grid + static_cast<int>(edges.size()) * std::max(0, box.refine_levels);
  if (report && last && box.refine_levels > 0 && edges.empty()) report(grid, grid);
  for (int level = 0; level < box.refine_levels && !edges.empty(); ++level) {
    std::vector<DeformParams> mids;
    mids.reserve(edges.size());
    for (const Edge& e : edges) mids.push_back(mid(e.valid_side, e.invalid_side));
    std::vector<QualitySample> out;
    GAIT_RETURN_IF_ERROR(evaluate_all(rig, mids, &out, threads, static_cast<int>(samples.size()),
                                      total, /*last=*/last && level + 1 == box.refine_levels,
                                      report));
    for (size_t i = 0; i < edges.size(); ++i) {
      if (out[i].valid()) edges[i].valid_side = mids[i];
      else edges[i].invalid_side = mids[i];
    }
    samples.insert(samples.end(), out.begin(), out.end());
    refined += static_cast<int>(out.size());
  }

  *refined_out = refined;
  *out = std::move(samples);
  return Status::Ok();
}

Result<BakeResult> bake(const Cycle& cycle, const BakeOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  GAIT_RETURN_IF_ERROR(validate(o.box));
  Result<std::shared_ptr<const MotionAsset>> prepared = MotionAsset::prepare(cycle, o.settings);
  if (!prepared.ok()) return prepared.status();
  const MotionAsset& rig = **prepared;
  const ParamBox& box = o.box;
  if (1LL * box.turn.count * box.stride.count * box.facing.count * box.cadence.count > 20'000'000)
    return Status{StatusCode::kOutOfRange, "box: the parameter grid has over 20 million points"};
  if (o.threads < 0 || o.threads > max_bake_threads())
    return Status{StatusCode::kOutOfRange,
                  "bake: threads " + std::to_string(o.threads) + " is outside 0.." +
                      std::to_string(max_bake_threads()) + " (4 x the " +
                      std::to_string(std::max(1u, std::thread::hardware_concurrency())) +
                      " hardware threads; 0 = all of them)"};
  const int threads =
      o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  // 1. The forward walk's samples; 2. the same box on the walk played
  // backward.
  std::vector<QualitySample> samples, backward;
  int refined = 0, backward_refined = 0;
  const int backward_grid = o.backward ? box.grid_count() : 0;
  GAIT_RETURN_IF_ERROR(sample_box(rig, box, threads, o.progress, 0, backward_grid,
                                  /*last=*/!o.backward, &samples, &refined));
  if (o.backward) {
    Result<std::shared_ptr<const MotionAsset>> back =
        MotionAsset::prepare(reversed(cycle), o.settings);
    if (!back.ok()) return back.status();
    GAIT_RETURN_IF_ERROR(sample_box(**back, box, threads, o.progress,
                                    static_cast<int>(samples.size()), 0, /*last=*/true,
                                    &backward, &backward_refined));
  }

  BakeResult result;
  BakeStats& st = result.stats;
  st.samples = static_cast<int>(samples.size());
  st.grid_samples = box.grid_count();
  st.refined_samples = refined;
  st.backward_samples = static_cast<int>(backward.size());
  st.backward_refined_samples = backward_refined;
  for (const QualitySample& q : backward) st.backward_valid += q.valid();
  st.threads = threads;
  for (const QualitySample& q : samples) {
    if (q.valid()) ++st.valid;
    else ++st.discarded[static_cast<int>(q.reason)];
  }
  Result<std::shared_ptr<const MotionAsset>> asset =
      MotionAsset::create(cycle, o.settings, box, std::move(samples), std::move(backward));
  if (!asset.ok()) return asset.status();
  result.asset = *asset;
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

int max_bake_threads() {
  return 4 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::function<void(int, int)> terminal_progress_bar(const char* label) {
  if (!isatty(STDERR_FILENO)) return {};
  return [label](int done, int total) {
    constexpr int kWidth = 40;
    const int filled = total > 0 ? static_cast<int>(static_cast<long long>(done) * kWidth / total) : 0;
    char bar[kWidth + 1];
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = 0;
    std::fprintf(stderr, "\r%s [%s] %3d%%  %d/%d", label, bar,
                 total > 0 ? static_cast<int>(100LL * done / total) : 100, done, total);
    if (done >= total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

}  // namespace gait
