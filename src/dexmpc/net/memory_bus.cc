#include "dexmpc/net/memory_bus.h"

#include <stdexcept>

namespace dexmpc::net {
namespace {

FaultSettings Perfect() {
  FaultSettings f;
  f.capacity = 64;
  return f;
}

}  // namespace

MemoryBus::MemoryBus(int peers) : peers_(peers) {
  if (peers <= 0) throw std::invalid_argument("MemoryBus: needs a peer");
  links_.reserve(static_cast<size_t>(peers) * peers);
  for (int k = 0; k < peers * peers; ++k) links_.emplace_back(Perfect());
  ports_.reserve(peers);
  for (int from = 0; from < peers; ++from) ports_.emplace_back(this, from);
}

void MemoryBus::SetFaults(int from, int to, const FaultSettings& faults) {
  FaultSettings f = faults;
  f.seed = faults.seed + static_cast<uint32_t>(peers_ * from + to);
  link(from, to) = FaultInjector(f);
}

size_t MemoryBus::Pop(int to, std::span<uint8_t> out, int* source) {
  for (int from = 0; from < peers_; ++from) {
    if (const size_t n = Pop(from, to, out)) {
      if (source) *source = from;
      return n;
    }
  }
  return 0;
}

size_t MemoryBus::Pop(int from, int to, std::span<uint8_t> out) { return link(from, to).Pop(now, out); }

void MemoryBus::Port::Send(int to, std::span<const uint8_t> datagram) { bus->link(from, to).Push(datagram, bus->now); }

}  // namespace dexmpc::net
