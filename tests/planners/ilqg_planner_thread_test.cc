// iLQG on two worker threads: the same result to the bit as on one, run after run. (MuJoCo 2.2.2's
// mjd_transitionFD writes to the model it is given, so workers sharing one model race; each
// worker has its own copy.) Also runs under ThreadSanitizer.
#include <gtest/gtest.h>

#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {
namespace {

std::vector<double> Plan(const Task& task, int threads, double object_shift) {
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), threads);
  PlannerState state;
  state.Allocate(task.model.get());
  task.InitialState(state.state.data());
  // an object off its resting pose, touching the fingers' targets less symmetrically
  state.state[12] += object_shift;
  state.state[14] += 0.01;
  planner.SetState(state);
  for (int i = 0; i < 3; ++i) planner.Iterate();
  return planner.nominal().states;
}

TEST(IlqgPlannerThread, TwoWorkersGiveTheSameBitsAsOne) {
  const Task task = LoadTask(std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml");
  for (double shift : {0.0, 0.013}) {
    const std::vector<double> one = Plan(task, 1, shift);
    const std::vector<double> two = Plan(task, 2, shift);
    const std::vector<double> again = Plan(task, 2, shift);
    ASSERT_EQ(one.size(), two.size());
    for (size_t i = 0; i < one.size(); ++i) {
      ASSERT_EQ(one[i], two[i]) << "state entry " << i;
      ASSERT_EQ(two[i], again[i]) << "state entry " << i;
    }
  }
}

}  // namespace
}  // namespace dexmpc
