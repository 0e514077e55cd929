#include "gait/runtime/batch.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <system_error>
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

// Written under `m` by run(), read by the workers after they saw `round`
// change under it; `next` is the only thing shared while the jobs run.
struct ThreadPool::Shared {
  std::mutex batch;  // one run() at a time
  std::mutex m;
  std::condition_variable wake, done;
  long round = 0;
  bool stop = false;
  Job job = nullptr;
  void* data = nullptr;
  int count = 0;
  int pending = 0;  // workers still in this round
  std::atomic<int> next{0};
  std::vector<std::thread> workers;

  void work() {
    for (int j = next.fetch_add(1); j < count; j = next.fetch_add(1)) job(data, j);
  }
  void loop() {
    long seen = 0;
    for (;;) {
      {
        std::unique_lock lock(m);
        wake.wait(lock, [&] { return stop || round != seen; });
        if (stop) return;
        seen = round;
      }
      work();
      std::lock_guard lock(m);
      if (--pending == 0) done.notify_one();
    }
  }
  void shut_down() {
    {
      std::lock_guard lock(m);
      stop = true;
    }
    wake.notify_all();
    for (std::thread& t : workers) t.join();
  }
};

Result<std::unique_ptr<ThreadPool>> ThreadPool::create(int threads) {
  if (threads < 1 || threads > 64)
    return Status(StatusCode::kInvalidArgument,
                  "ThreadPool: threads must be 1..64, got " + std::to_string(threads));
  auto shared = std::make_unique<Shared>();
  shared->workers.reserve(static_cast<size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) {
    try {
      shared->workers.emplace_back([s = shared.get()] { s->loop(); });
    } catch (const std::system_error& e) {
      shared->shut_down();
      return Status(StatusCode::kUnsupported, "ThreadPool: the system refused to start thread " +
                                                  std::to_string(t + 1) + " of " +
                                                  std::to_string(threads) + ": " + e.what());
    }
  }
  return std::unique_ptr<ThreadPool>(new ThreadPool(std::move(shared)));
}

ThreadPool::ThreadPool(std::unique_ptr<Shared> shared) : shared_(std::move(shared)) {}

ThreadPool::~ThreadPool() {
  std::lock_guard batch(shared_->batch);
  shared_->shut_down();
}

int ThreadPool::threads() const { return static_cast<int>(shared_->workers.size()) + 1; }

void ThreadPool::run(int job_count, Job job, void* data) {
  if (job_count <= 0) return;
  Shared& s = *shared_;
  std::lock_guard batch(s.batch);
  if (s.workers.empty() || job_count == 1) {
    for (int j = 0; j < job_count; ++j) job(data, j);
    return;
  }
  {
    std::lock_guard lock(s.m);
    s.job = job;
    s.data = data;
    s.count = job_count;
    s.next.store(0);
    s.pending = static_cast<int>(s.workers.size());
    ++s.round;
  }
  s.wake.notify_all();
  s.work();
  std::unique_lock lock(s.m);
  s.done.wait(lock, [&] { return s.pending == 0; });
}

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
