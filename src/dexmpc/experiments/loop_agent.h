/// \file
/// The planner and the agent of a closed loop, from the options `run` and `experiment` share (the
/// command line's: apps/dexmpc/loop_options.h): how the agent plans (mode, latency, threads,
/// iterations) and an optional video.
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "dexmpc/agent/agent.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

struct LoopOptions {
  std::optional<AgentMode> mode;  ///< none: lockstep (or an experiment's)
  double latency = NAN;           ///< lockstep: seconds from a plan's state to its use; NaN: 20 ms (or an experiment's)
  /// seconds between plan starts, at least (AgentSettings::min_period): the paper's update period,
  /// the lockstep latency's default. Re-planning faster held worse (docs/sweep.md, levers)
  double min_period = 0.02;
  int threads = 2;                ///< planner threads
  int iterations = 0;             ///< iLQG iterations per update; 0: the task's
  std::string video;              ///< an mp4 of the world with the plan's trace
};

/// The agent borrows the planner: keep them together.
struct LoopAgent {
  std::unique_ptr<IlqgPlanner> planner;
  std::unique_ptr<Agent> agent;
};
/// The task's planner settings with options.iterations over them, and the agent in options.mode.
LoopAgent MakeLoopAgent(const Task& task, const LoopOptions& options);

}  // namespace dexmpc
