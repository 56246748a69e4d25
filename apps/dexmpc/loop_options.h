// The real-time report `run`, `experiment` and `control` print (their loop options are run options:
// apps/dexmpc/plant_options.h).
#pragma once

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/loop_agent.h"

namespace dexmpc {

// Prints a real-time run's update rate and lag (nothing in lockstep).
void PrintRealTimeReport(const RealTimeReport& report, const LoopOptions& options);

}  // namespace dexmpc
