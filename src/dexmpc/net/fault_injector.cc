#include "dexmpc/net/fault_injector.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace dexmpc::net {

FaultInjector::FaultInjector(const FaultSettings& s) : settings_(s), rng_(s.seed), slots_(std::max(1, s.capacity)) {
  for (double p : {s.loss, s.duplication, s.reordering}) {
    if (!(p >= 0 && p <= 1)) throw std::invalid_argument("FaultSettings: probabilities must lie in [0, 1]");
  }
  if (!(s.jitter >= 0 && s.reorder_delay >= 0)) throw std::invalid_argument("FaultSettings: delays must be >= 0");
  for (Slot& slot : slots_) slot.bytes.resize(kMaxDatagramSize);
}

void FaultInjector::Hold(std::span<const uint8_t> datagram, int source, double due) {
  for (Slot& slot : slots_) {
    if (slot.used) continue;
    slot.used = true;
    slot.due = due;
    slot.source = source;
    slot.size = std::min(datagram.size(), slot.bytes.size());
    std::memcpy(slot.bytes.data(), datagram.data(), slot.size);
    return;
  }
  ++counters_.overflowed;
}

void FaultInjector::Push(std::span<const uint8_t> datagram, double now, int source) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (u(rng_) < settings_.loss) {
    ++counters_.lost;
    return;
  }
  const int copies = u(rng_) < settings_.duplication ? 2 : 1;
  counters_.duplicated += copies - 1;
  for (int c = 0; c < copies; ++c) {
    double due = now + settings_.jitter * u(rng_);
    if (u(rng_) < settings_.reordering) {
      due += settings_.reorder_delay;
      ++counters_.reordered;
    }
    Hold(datagram, source, due);
  }
}

size_t FaultInjector::Pop(double now, std::span<uint8_t> buffer, int* source) {
  Slot* earliest = nullptr;
  for (Slot& slot : slots_) {
    if (slot.used && slot.due <= now && (!earliest || slot.due < earliest->due)) earliest = &slot;
  }
  if (!earliest) return 0;
  earliest->used = false;
  if (source) *source = earliest->source;
  const size_t n = std::min(earliest->size, buffer.size());
  std::memcpy(buffer.data(), earliest->bytes.data(), n);
  return n;
}

}  // namespace dexmpc::net
