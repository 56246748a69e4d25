// first_controls [TASK]: plans from the task's keyframe with iLQG and prints the plan's first
// controls, one per actuator (default TASK: the installed lift task).
#include <cstdio>

#include "dexmpc/core/planner_state.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/task/task.h"

int main(int argc, char** argv) try {
  const dexmpc::Task task = dexmpc::LoadTask(argc > 1 ? argv[1] : DEXMPC_LIFT_TASK);
  dexmpc::IlqgPlanner planner(task, dexmpc::ReadIlqgSettings(task.model.get(), task.path), 2);
  dexmpc::PlannerState state;
  state.Allocate(task.model.get());
  task.InitialState(state.state.data());
  planner.SetState(state);
  for (int i = 0; i < 10; ++i) planner.Iterate();
  dexmpc::Policy policy;
  planner.AllocatePolicy(&policy);
  planner.GetPolicy(&policy);
  for (int i = 0; i < task.model->nu; ++i) {
    std::printf("%s %.6g\n", mj_id2name(task.model.get(), mjOBJ_ACTUATOR, i), policy.controls()[i]);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "first_controls: %s\n", e.what());
  return 1;
}
