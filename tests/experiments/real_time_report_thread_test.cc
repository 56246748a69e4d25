// The closed loop's real-time report: the planner's rate and the world's lag on the wall clock.
#include <gtest/gtest.h>

#include "../common/planning_loop.h"

namespace dexmpc {
namespace {

const std::string kCartPole = std::string(DEXMPC_SOURCE_DIR) + "/models/cartpole/task.xml";

RealTimeReport RunCartPole(AgentMode mode, double duration, size_t* updates) {
  const PlanningLoopRun run = RunOnPlanningModel(LoadTask(kCartPole), duration, 1, mode);
  *updates = run.updates;
  return run.real_time;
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
