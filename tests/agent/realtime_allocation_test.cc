// The real-time path allocates nothing after start-up: planning iterations, publishing, reading
// and evaluating the policy. Every operator new and malloc of this test binary is counted.
#include <gtest/gtest.h>

#include "dexmpc/agent/agent.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

#include "../common/allocation_counter.h"

namespace dexmpc {
namespace {

TEST(RealTimeAllocation, PlanningAndControlAllocateNothingAfterStartUp) {
  const Task task = LoadTask(std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml");
  const mjModel* m = task.model.get();
  IlqgPlanner planner(task, ReadIlqgSettings(m, task.path), 2);
  Agent agent(&planner, AgentSettings{});
  PlannerState state;
  state.Allocate(m);
  task.InitialState(state.state.data());
  Policy sizing;
  sizing.Allocate(m, 1);
  std::vector<double> work(sizing.WorkSize()), ctrl(m->nu);
  std::vector<AgentUpdate> updates;
  updates.reserve(1000);
  // start-up: the first plans size every buffer
  double t = 0;
  for (int i = 0; i < 6; ++i, t += 0.01) {
    state.time = t;
    agent.SetState(state);
    agent.Tick(t);
  }
  const long allocations = CountAllocations([&] {
  for (int i = 0; i < 10; ++i, t += 0.01) {
    state.time = t;
    agent.SetState(state);
    agent.Tick(t);  // plans (iLQG iteration on the pool) and publishes
    const Policy* p = agent.policy();
    if (!p) FAIL() << "no policy";
    p->Action(m, t, state.state.data(), ctrl.data(), work.data());
    agent.TakeUpdates(&updates);
  }
  });
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace dexmpc
