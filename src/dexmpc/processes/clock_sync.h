/// \file
/// A sender's clock as this process sees it, from the timestamps of the sender's datagrams: the
/// offset is the smallest (receipt - timestamp) over a sliding window. On one host (one monotonic
/// clock) it is the smallest one-way delay; across hosts it is the clocks' offset plus that delay,
/// which is what putting this process's times on the sender's clock needs. The window is kept as
/// two halves, so the estimate follows a drifting clock within `window` seconds; no allocation.
#pragma once

#include <cmath>
#include <cstdint>

namespace dexmpc {

class ClockSync {
 public:
  explicit ClockSync(double window = 2.0) : window_(window) {}

  /// A datagram stamped sender_time (the sender's clock) received at local_time (this one's).
  void Add(double sender_time, double local_time);

  bool valid() const { return samples_ > 0; }
  /// local = sender + offset (NaN before the first datagram)
  double offset() const { return valid() ? std::fmin(current_min_, previous_min_) : NAN; }
  double ToSender(double local_time) const { return local_time - offset(); }
  uint64_t samples() const { return samples_; }

 private:
  double window_;
  double half_start_ = NAN;
  double current_min_ = INFINITY, previous_min_ = INFINITY;
  uint64_t samples_ = 0;
};

}  // namespace dexmpc
