/// \file
/// Hands plans from the planner thread to the controller thread without copies or allocation.
///
/// Triple buffering: the writer fills back(), then Publish() swaps it with the middle buffer
/// under a short lock; the reader's Acquire() swaps the middle buffer with its front buffer
/// when a newer plan is there, and returns the front buffer, which only the reader touches
/// until its next Acquire(). One writer thread and one reader thread.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>

#include "dexmpc/planners/policy.h"

namespace dexmpc {

class PolicyExchange {
 public:
  /// Sizes the three buffers (e.g. with Planner::AllocatePolicy).
  template <typename AllocateFn>
  void Allocate(AllocateFn&& allocate) {
    for (Policy& p : buffers_) allocate(&p);
  }

  /// Writer: the buffer to fill next.
  Policy* back() { return &buffers_[back_]; }
  /// Writer: makes back() the newest plan. The previous newest, if never acquired, is dropped.
  void Publish();

  /// Reader: the newest plan published, or nullptr before the first. Valid until the next call.
  const Policy* Acquire();

  uint64_t published() const;

 private:
  std::array<Policy, 3> buffers_;
  mutable std::mutex mutex_;
  int back_ = 0;        // writer's
  int middle_ = 1;      // guarded by mutex_
  int front_ = 2;       // reader's
  bool fresh_ = false;  // middle_ holds a plan the reader has not taken; guarded by mutex_
  bool has_front_ = false;  // reader's
  uint64_t published_ = 0;  // guarded by mutex_
};

}  // namespace dexmpc
