// Ticking many controllers at once, split over threads: a thread count
// (threads started for the call), a ThreadPool kept from batch to batch, or
// the engine's own job system. Each controller is independent, so the
// results are bit-identical to ticking them one by one on one thread,
// whatever the split.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "gait/core/math.h"
#include "gait/core/status.h"

namespace gait {

class Controller;

// One controller's command for a tick (Controller::tick()'s arguments).
struct TickInput {
  float dt = 0.0f;         // s, finite, >= 0
  Vec2 velocity{0.0f};     // desired world velocity (x, z), m/s
  float heading = 0.0f;    // desired facing (rad)
};

// An engine's job system: run() calls job(data, i) once for every i in
// [0, job_count), on any threads, in any order, and returns when all have
// returned. Gait calls run() once per batch, from the calling thread.
class JobSystem {
 public:
  using Job = void (*)(void* data, int index);
  virtual ~JobSystem() = default;
  virtual void run(int job_count, Job job, void* data) = 0;
};

// A JobSystem of its own for callers without one: threads started once and
// asleep between batches. Starting threads for every call (BatchOptions::
// threads) costs a new thread's start and its first placement on a core in
// every batch; a pool's threads wake where they last ran (BM_Crowd in
// tests/bench/batch_bench.cpp measures both). The calling thread of run()
// takes jobs too, so a pool of `threads` starts threads - 1. run() may be
// called from any thread, one batch at a time (a second caller waits), and
// not from inside one of its own jobs. The destructor waits for the running
// batch and joins the threads.
class ThreadPool final : public JobSystem {
 public:
  // threads: 1..64 (1: run() does every job on the calling thread).
  // kUnsupported when the system refuses a thread (none is left running).
  static Result<std::unique_ptr<ThreadPool>> create(int threads);
  ~ThreadPool() override;
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const;
  void run(int job_count, Job job, void* data) override;

 private:
  struct Shared;
  explicit ThreadPool(std::unique_ptr<Shared> shared);
  std::unique_ptr<Shared> shared_;
};

struct BatchOptions {
  // Threads to split the batch over when `jobs` is null: 1 = the calling
  // thread alone; n > 1 starts n - 1 threads for the call (they allocate
  // their stacks through the system, not through any allocator); 1..64.
  int threads = 1;
  // The engine's job system, or a ThreadPool: the batch becomes jobs of
  // `job_size` controllers each (the last may be smaller). `threads` is
  // then unused.
  JobSystem* jobs = nullptr;
  // Controllers per job (or per claim of a thread): large enough to pay for
  // the hand-over, small enough to balance; >= 1.
  int job_size = 64;
};

// Ticks controllers[i] with inputs[i]. Entries are independent: a failing
// one (a null controller, a bad input) leaves its controller unchanged and
// the others are still ticked; `results` (empty or one per entry) gets
// each entry's code. Returns the first failing entry's status (its index
// in the message), kInvalidArgument when the spans' sizes differ or an
// option is out of range (then nothing is ticked). The same controller may
// not appear twice. Allocates nothing unless threads > 1.
Status tick_batch(std::span<Controller* const> controllers, std::span<const TickInput> inputs,
                  const BatchOptions& options = {}, std::span<StatusCode> results = {});

}  // namespace gait
