// dexmpc plan TASK: optimise from the task's initial state, printing cost and phase times.
#include <cstdio>
#include <memory>

#include "apps/dexmpc/commands.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

void AddPlanCommand(CLI::App& app) {
  struct Options {
    std::string task;
    int iterations = 10;
    int threads = 2;
    int horizon = 0;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("plan", "Optimise from the task's initial state and print each iteration");
  cmd->add_option("task", options->task, "task file")->required();
  cmd->add_option("--iterations", options->iterations, "iLQG iterations")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", options->threads, "worker threads")->check(CLI::PositiveNumber);
  cmd->add_option("--horizon", options->horizon, "knots (default: the task's)")->check(CLI::NonNegativeNumber);
  cmd->callback([options] {
    const Task task = LoadTask(options->task);
    IlqgSettings settings = ReadIlqgSettings(task.model.get(), task.path);
    if (options->horizon > 0) settings.horizon = options->horizon;
    IlqgPlanner planner(task, settings, options->threads);
    PlannerState state;
    state.Allocate(task.model.get());
    task.InitialState(state.state.data());
    planner.SetState(state);
    std::printf("%4s %12s %12s %8s %10s %9s %9s %9s %9s %9s\n", "iter", "start cost", "cost", "alpha",
                "mu", "rollout", "derivs", "backward", "forward", "total ms");
    for (int i = 0; i < options->iterations; ++i) {
      const IterationReport r = planner.Iterate();
      std::printf("%4d %12.6g %12.6g %8.3g %10.3g %9.3f %9.3f %9.3f %9.3f %9.3f\n", i, r.warm_start_cost,
                  r.cost, r.alpha, r.regularization, r.times.rollout, r.times.derivatives,
                  r.times.backward, r.times.forward, r.times.total);
    }
  });
}

}  // namespace dexmpc
