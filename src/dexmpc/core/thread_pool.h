/// \file
/// A fixed pool of worker threads that runs parallel-for loops.
///
/// ParallelFor(n, f) calls f(job, worker) for job = 0..n-1 across the calling thread (worker 0)
/// and the pool's threads (workers 1..size()-1), and returns when all are done. Which worker runs
/// which job varies from call to call: a job must depend only on its index and on per-worker
/// scratch that it fully resets. No allocation after construction.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace dexmpc {

class ThreadPool {
 public:
  /// size: total workers including the caller (>= 1).
  explicit ThreadPool(int size);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(threads_.size()) + 1; }

  template <typename F>
  void ParallelFor(int n, F&& f) {
    Run(n, [](void* context, int job, int worker) { (*static_cast<F*>(context))(job, worker); },
        const_cast<void*>(static_cast<const void*>(&f)));
  }

 private:
  using Trampoline = void (*)(void* context, int job, int worker);
  void Run(int n, Trampoline trampoline, void* context);
  void WorkerLoop(int worker);
  void Drain(int worker);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  uint64_t generation_ = 0;  // incremented per Run; guarded by mutex_
  int active_ = 0;           // workers still inside the current Run; guarded by mutex_
  bool stop_ = false;        // guarded by mutex_
  // the current loop: set under mutex_ before workers are woken
  Trampoline trampoline_ = nullptr;
  void* context_ = nullptr;
  int jobs_ = 0;
  std::atomic<int> next_{0};
};

}  // namespace dexmpc
