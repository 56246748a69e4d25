#include "dexmpc/agent/policy_exchange.h"

#include <utility>

namespace dexmpc {

void PolicyExchange::Publish() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::swap(back_, middle_);
  fresh_ = true;
  ++published_;
}

const Policy* PolicyExchange::Acquire() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fresh_) {
      std::swap(front_, middle_);
      fresh_ = false;
      has_front_ = true;
    }
  }
  return has_front_ ? &buffers_[front_] : nullptr;
}

uint64_t PolicyExchange::published() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return published_;
}

}  // namespace dexmpc
