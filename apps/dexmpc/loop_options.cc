#include "apps/dexmpc/loop_options.h"

#include <cstdio>

namespace dexmpc {

void AddLoopOptions(CLI::App* cmd, LoopOptions* o) {
  cmd->add_option("--mode", o->mode, "lockstep or realtime (default: the experiment's, else lockstep)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  cmd->add_option("--latency", o->latency, "lockstep: seconds from a plan's state to its use (default: the experiment's, else 0.02)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--min-plan-period", o->min_period, "seconds between plan starts, at least (both modes; default 0.02; 0: as fast as the planner goes)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--threads", o->threads, "planner threads")->check(CLI::PositiveNumber);
  cmd->add_option("--iterations", o->iterations, "iLQG iterations per update (default: the task's)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--video", o->video, "write an mp4 of the world with the plan's trace (needs a display: xvfb-run)");
}

void PrintRealTimeReport(const RealTimeReport& rt, const LoopOptions& o) {
  if (rt.wall_seconds <= 0) return;
  char cap[96] = "";
  if (o.min_period > 0) std::snprintf(cap, sizeof cap, " (at most %.0f: --min-plan-period %g)", 1 / o.min_period, o.min_period);
  std::printf("real time: %.1f planner updates per second%s; the world trailed the wall clock by %.2f ms on "
              "average, %.2f ms at most\n",
              rt.updates_per_second, cap, rt.mean_lag_ms, rt.max_lag_ms);
}

}  // namespace dexmpc
