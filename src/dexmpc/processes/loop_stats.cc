#include "dexmpc/processes/loop_stats.h"

#include <algorithm>

namespace dexmpc {

LoopStats::LoopStats() : bins_(5000, 0) {}

void LoopStats::Tick(double time) {
  if (ticks_ == 0) {
    first_ = time;
  } else {
    const double period = time - last_;
    if (period > max_) {
      max_ = period;
      max_at_ = time - first_;
    }
    const auto bin = static_cast<size_t>(std::max(0.0, period) / kBin);
    ++bins_[std::min(bin, bins_.size() - 1)];
  }
  last_ = time;
  ++ticks_;
}

LoopFigures LoopStats::Figures() const {
  LoopFigures f;
  f.ticks = ticks_;
  if (ticks_ < 2) return f;
  const uint64_t periods = ticks_ - 1;
  f.rate_hz = last_ > first_ ? periods / (last_ - first_) : 0;
  f.max_ms = max_ * 1e3;
  f.max_at_s = max_at_;
  // a quantile is the upper edge of the bin it falls in
  auto quantile = [&](double q) {
    const auto rank = static_cast<uint64_t>(q * periods);
    uint64_t seen = 0;
    for (size_t b = 0; b < bins_.size(); ++b) {
      seen += bins_[b];
      if (seen > rank) return std::min((b + 1) * kBin, max_) * 1e3;
    }
    return f.max_ms;
  };
  f.p50_ms = quantile(0.5);
  f.p99_ms = quantile(0.99);
  return f;
}

}  // namespace dexmpc
