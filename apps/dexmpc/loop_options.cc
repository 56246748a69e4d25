#include "apps/dexmpc/loop_options.h"

#include <cstdio>

namespace dexmpc {

void PrintRealTimeReport(const RealTimeReport& rt, const LoopOptions& o) {
  if (rt.wall_seconds <= 0) return;
  char cap[96] = "";
  if (o.min_period > 0) std::snprintf(cap, sizeof cap, " (at most %.0f: --min-plan-period %g)", 1 / o.min_period, o.min_period);
  std::printf("real time: %.1f planner updates per second%s; the world trailed the wall clock by %.2f ms on "
              "average, %.2f ms at most\n",
              rt.updates_per_second, cap, rt.mean_lag_ms, rt.max_lag_ms);
}

}  // namespace dexmpc
