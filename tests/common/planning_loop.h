// A closed loop on the planning model as its own world (the plan's torques applied as they are),
// for tests that need one run and its results.
#pragma once

#include <vector>

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/torque_plant.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {

struct PlanningLoopRun {
  std::vector<RunSample> samples;
  size_t updates = 0;
  RealTimeReport real_time;
};

// Runs the task's own planner (its settings, `threads` workers) for `duration` simulated seconds
// from its initial state, in lockstep (20 ms latency) or in real time.
inline PlanningLoopRun RunOnPlanningModel(const Task& task, double duration, int threads,
                                          AgentMode mode = AgentMode::kLockstep) {
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), threads);
  AgentSettings agent_settings;
  agent_settings.mode = mode;
  Agent agent(&planner, agent_settings);
  TorquePlant plant(task);
  ClosedLoopSettings settings;
  settings.duration = duration;
  ClosedLoop loop(task, &plant, &agent, settings);
  loop.Run(nullptr);
  return {loop.samples(), loop.updates().size(), loop.real_time_report()};
}

}  // namespace dexmpc
