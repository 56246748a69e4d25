#include "dexmpc/processes/clock_sync.h"

namespace dexmpc {

void ClockSync::Add(double sender_time, double local_time) {
  if (!std::isfinite(sender_time) || !std::isfinite(local_time)) return;
  if (std::isnan(half_start_)) half_start_ = local_time;
  if (local_time - half_start_ > 0.5 * window_) {
    previous_min_ = current_min_;
    current_min_ = INFINITY;
    half_start_ = local_time;
  }
  current_min_ = std::fmin(current_min_, local_time - sender_time);
  ++samples_;
}

}  // namespace dexmpc
