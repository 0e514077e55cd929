#include "gait/runtime/batch.h"

#include <algorithm>
#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "gait/runtime/controller.h"

namespace gait {
namespace {

struct Batch {
  std::span<Controller* const> controllers;
  std::span<const TickInput> inputs;
  std::span<StatusCode> results;
  size_t job_size = 64;
  // The lowest failing entry (first in order, whatever thread found it).
  std::atomic<size_t> first_failure{SIZE_MAX};

  void run_range(size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      Controller* c = controllers[i];
      StatusCode code = StatusCode::kInvalidArgument;
      if (c) code = c->tick(inputs[i].dt, inputs[i].velocity, inputs[i].heading).code();
      if (!results.empty()) results[i] = code;
      if (code != StatusCode::kOk) {
        size_t seen = first_failure.load(std::memory_order_relaxed);
        while (i < seen && !first_failure.compare_exchange_weak(seen, i)) {
        }
      }
    }
  }
  void run_job(int job) {
    const size_t begin = static_cast<size_t>(job) * job_size;
    run_range(begin, std::min(begin + job_size, controllers.size()));
  }
};

}  // namespace

Status tick_batch(std::span<Controller* const> controllers, std::span<const TickInput> inputs,
                  const BatchOptions& options, std::span<StatusCode> results) {
  if (controllers.size() != inputs.size())
    return {StatusCode::kInvalidArgument, "tick_batch: " + std::to_string(controllers.size()) +
                                              " controllers but " + std::to_string(inputs.size()) +
                                              " inputs"};
  if (!results.empty() && results.size() != controllers.size())
    return {StatusCode::kInvalidArgument, "tick_batch: results must be empty or one per entry"};
  if (options.threads < 1 || options.threads > 64)
    return {StatusCode::kInvalidArgument,
            "tick_batch: threads must be 1..64, got " + std::to_string(options.threads)};
  if (options.job_size < 1)
    return {StatusCode::kInvalidArgument,
            "tick_batch: job_size must be >= 1, got " + std::to_string(options.job_size)};
  Batch b;
  b.controllers = controllers;
  b.inputs = inputs;
  b.results = results;
  b.job_size = static_cast<size_t>(options.job_size);
  const size_t n = controllers.size();
  const int jobs = static_cast<int>((n + b.job_size - 1) / b.job_size);
  if (options.jobs) {
    if (jobs > 0)
      options.jobs->run(jobs, [](void* data, int i) { static_cast<Batch*>(data)->run_job(i); }, &b);
  } else if (options.threads == 1 || jobs <= 1) {
    b.run_range(0, n);
  } else {
    // Threads claim jobs from a shared counter, so that cheap entries
    // (standing characters) do not leave a thread idle.
    std::atomic<int> next{0};
    auto work = [&b, &next, jobs]() {
      for (int j = next.fetch_add(1); j < jobs; j = next.fetch_add(1)) b.run_job(j);
    };
    const int extra = std::min(options.threads, jobs) - 1;
    std::vector<std::jthread> pool;
    pool.reserve(static_cast<size_t>(extra));
    for (int t = 0; t < extra; ++t) pool.emplace_back(work);
    work();
  }
  const size_t bad = b.first_failure.load();
  if (bad == SIZE_MAX) return Status::Ok();
  if (!controllers[bad]) return {StatusCode::kInvalidArgument, "tick_batch: [" + std::to_string(bad) + "]: the controller is null"};
  // Ticking again would change nothing: a failing tick leaves its
  // controller as it was; this gives the message.
  const Status s = controllers[bad]->tick(inputs[bad].dt, inputs[bad].velocity, inputs[bad].heading);
  return {s.code(), "tick_batch: [" + std::to_string(bad) + "]: " + s.message()};
}

}  // namespace gait
