#include "dexmpc/experiments/loop_agent.h"

#include <cmath>

namespace dexmpc {

LoopAgent MakeLoopAgent(const Task& task, const LoopOptions& o) {
  IlqgSettings settings = ReadIlqgSettings(task.model.get(), task.path);
  if (o.iterations > 0) settings.iterations = o.iterations;
  LoopAgent result;
  result.planner = std::make_unique<IlqgPlanner>(task, settings, o.threads);
  AgentSettings agent_settings;
  agent_settings.mode = o.mode.value_or(AgentMode::kLockstep);
  if (std::isfinite(o.latency)) agent_settings.latency = o.latency;
  agent_settings.min_period = o.min_period;
  result.agent = std::make_unique<Agent>(result.planner.get(), agent_settings);
  return result;
}

}  // namespace dexmpc
