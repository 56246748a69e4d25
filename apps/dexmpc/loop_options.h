// The command line's options `run` and `experiment` share (LoopOptions, experiments/loop_agent.h,
// which makes the planner and agent from them), and the real-time report they print.
#pragma once

#include <CLI/CLI.hpp>

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/loop_agent.h"

namespace dexmpc {

void AddLoopOptions(CLI::App* cmd, LoopOptions* options);

// Prints a real-time run's update rate and lag (nothing in lockstep).
void PrintRealTimeReport(const RealTimeReport& report, const LoopOptions& options);

}  // namespace dexmpc
