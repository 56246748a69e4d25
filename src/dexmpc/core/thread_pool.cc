#include "dexmpc/core/thread_pool.h"

namespace dexmpc {

ThreadPool::ThreadPool(int size) {
  for (int w = 1; w < size; ++w) threads_.emplace_back([this, w] { WorkerLoop(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void ThreadPool::Drain(int worker) {
  for (int job = next_.fetch_add(1); job < jobs_; job = next_.fetch_add(1)) {
    trampoline_(context_, job, worker);
  }
}

void ThreadPool::Run(int n, Trampoline trampoline, void* context) {
  if (threads_.empty() || n <= 1) {
    for (int job = 0; job < n; ++job) trampoline(context, job, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    trampoline_ = trampoline;
    context_ = context;
    jobs_ = n;
    next_.store(0);
    active_ = static_cast<int>(threads_.size());
    ++generation_;
  }
  start_.notify_all();
  Drain(0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return active_ == 0; });
}

void ThreadPool::WorkerLoop(int worker) {
  uint64_t seen = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    Drain(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--active_ == 0) done_.notify_one();
    }
  }
}

}  // namespace dexmpc
