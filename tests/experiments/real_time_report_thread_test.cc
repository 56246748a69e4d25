// The closed loop's real-time report: the planner's rate and the world's lag on the wall clock.
#include <gtest/gtest.h>

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/torque_plant.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {
namespace {

const std::string kCartPole = std::string(DEXMPC_SOURCE_DIR) + "/models/cartpole/task.xml";

RealTimeReport RunCartPole(AgentMode mode, double duration, size_t* updates) {
  const Task task = LoadTask(kCartPole);
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 1);
  AgentSettings agent_settings;
  agent_settings.mode = mode;
  Agent agent(&planner, agent_settings);
  TorquePlant plant(task);
  ClosedLoopSettings settings;
  settings.duration = duration;
  ClosedLoop loop(task, &plant, &agent, settings);
  loop.Run(nullptr);
  *updates = loop.updates().size();
  return loop.real_time_report();
}

TEST(RealTimeReportThread, CountsThePlannersUpdatesOnTheWallClock) {
  size_t updates = 0;
  const RealTimeReport r = RunCartPole(AgentMode::kRealTime, 0.5, &updates);
  // the loop keeps simulated time on the wall clock: it cannot end before 0.5 s
  EXPECT_GE(r.wall_seconds, 0.5);
  EXPECT_LT(r.wall_seconds, 30.0);
  ASSERT_GT(updates, 0u);
  EXPECT_DOUBLE_EQ(r.updates_per_second, updates / r.wall_seconds);
  EXPECT_GE(r.mean_lag_ms, 0.0);
  EXPECT_GE(r.max_lag_ms, r.mean_lag_ms);
}

TEST(RealTimeReportThread, IsEmptyInLockstep) {
  size_t updates = 0;
  const RealTimeReport r = RunCartPole(AgentMode::kLockstep, 0.2, &updates);
  EXPECT_GT(updates, 0u);
  EXPECT_EQ(r.wall_seconds, 0.0);
  EXPECT_EQ(r.updates_per_second, 0.0);
  EXPECT_EQ(r.max_lag_ms, 0.0);
}

}  // namespace
}  // namespace dexmpc
