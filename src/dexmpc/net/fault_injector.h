/// \file
/// Faults injected at a receiver, to test the processes against a bad network: each datagram that
/// arrives is lost with probability `loss`, else delayed by a uniform [0, jitter], copied a second
/// time with probability `duplication`, and held back a further `reorder_delay` with probability
/// `reordering` (so that later datagrams overtake it). Seeded; no allocation after construction
/// (at most `capacity` datagrams wait; more are dropped and counted).
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "dexmpc/net/messages.h"

namespace dexmpc::net {

struct FaultSettings {
  double loss = 0;           ///< probability
  double jitter = 0;         ///< s
  double duplication = 0;    ///< probability
  double reordering = 0;     ///< probability
  double reorder_delay = 0.002;  ///< s
  uint32_t seed = 1;
  int capacity = 256;        ///< datagrams waiting at most

  bool any() const { return loss > 0 || jitter > 0 || duplication > 0 || reordering > 0; }
};

struct FaultCounters {
  uint64_t lost = 0, duplicated = 0, reordered = 0, overflowed = 0;
};

class FaultInjector {
 public:
  /// Throws std::invalid_argument for probabilities outside [0, 1] or negative delays.
  explicit FaultInjector(const FaultSettings& settings);

  /// A datagram that arrived at `now` (s) from `source` (the sender's peer number, kept with it).
  void Push(std::span<const uint8_t> datagram, double now, int source = 0);
  /// The earliest datagram due by `now` into buffer (and its source into *source, when given);
  /// its size, or 0 when none is due.
  size_t Pop(double now, std::span<uint8_t> buffer, int* source = nullptr);

  const FaultCounters& counters() const { return counters_; }

 private:
  struct Slot {
    bool used = false;
    double due = 0;
    int source = 0;
    size_t size = 0;
    std::vector<uint8_t> bytes;  // kMaxDatagramSize, allocated once
  };
  void Hold(std::span<const uint8_t> datagram, int source, double due);

  FaultSettings settings_;
  std::mt19937 rng_;
  std::vector<Slot> slots_;
  FaultCounters counters_;
};

}  // namespace dexmpc::net
