/// \file
/// How steadily a process's loop ran: its rate and the distribution of its periods (p50, p99,
/// max), from the times of its ticks. Periods go into a histogram of 10 µs bins up to 50 ms
/// (longer ones into the last), allocated once.
#pragma once

#include <cstdint>
#include <vector>

namespace dexmpc {

struct LoopFigures {
  uint64_t ticks = 0;
  double rate_hz = 0;  ///< ticks per second between the first and the last
  double p50_ms = 0, p99_ms = 0, max_ms = 0;  ///< of the periods between ticks
  double max_at_s = 0;  ///< when the longest period ended, from the first tick
};

class LoopStats {
 public:
  LoopStats();
  /// A tick at `time` (s, any monotonic clock).
  void Tick(double time);
  LoopFigures Figures() const;

 private:
  static constexpr double kBin = 10e-6;
  std::vector<uint64_t> bins_;
  uint64_t ticks_ = 0;
  double first_ = 0, last_ = 0, max_ = 0, max_at_ = 0;
};

}  // namespace dexmpc
