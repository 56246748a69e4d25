// The options `run` and `experiment` share: how the agent plans (mode, latency, threads,
// iterations) and an optional video.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "dexmpc/agent/agent.h"
#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

struct LoopOptions {
  std::string mode = "lockstep";  // lockstep or realtime
  double latency = AgentSettings{}.latency;  // lockstep: seconds from a plan's state to its use
  int threads = 2;                // planner threads
  int iterations = 0;             // iLQG iterations per update; 0: the task's
  std::string video;              // an mp4 of the world with the plan's trace
};

void AddLoopOptions(CLI::App* cmd, LoopOptions* options);

// The planner and the agent of a task, from the options.
struct LoopAgent {
  std::unique_ptr<IlqgPlanner> planner;
  std::unique_ptr<Agent> agent;
};
LoopAgent MakeLoopAgent(const Task& task, const LoopOptions& options);

// Prints a real-time run's update rate and lag (nothing in lockstep).
void PrintRealTimeReport(const ClosedLoop& loop);

}  // namespace dexmpc
