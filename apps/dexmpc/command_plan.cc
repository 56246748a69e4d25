// dexmpc plan TASK: optimise from the task's initial state, printing cost and phase times, and
// optionally writing the plan (--out), which the Python module's Planner reproduces to the bit.
#include <cmath>
#include <cstdio>
#include <memory>

#include "apps/dexmpc/commands.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/state.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/task/task.h"

namespace dexmpc {
namespace {

// One row per knot 0..N: knot, time, state_0.., ctrl_0.., gain_0_0.. (gain_I_J: control I, tangent
// coordinate J), %.17g; the last knot has no controls or gains (nan).
void WritePlan(const std::string& path, const mjModel* m, const Policy& policy) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw InputError(path, "", "cannot write the plan here");
  const int nx = StateDim(m), ndx = TangentDim(m), nu = m->nu;
  std::fprintf(f, "knot,time");
  for (int i = 0; i < nx; ++i) std::fprintf(f, ",state_%d", i);
  for (int i = 0; i < nu; ++i) std::fprintf(f, ",ctrl_%d", i);
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < ndx; ++j) std::fprintf(f, ",gain_%d_%d", i, j);
  }
  std::fprintf(f, "\n");
  const int n = policy.horizon();
  for (int k = 0; k <= n; ++k) {
    std::fprintf(f, "%d,%.17g", k, policy.start_time() + k * policy.timestep());
    for (int i = 0; i < nx; ++i) std::fprintf(f, ",%.17g", policy.states()[k * nx + i]);
    for (int i = 0; i < nu; ++i) std::fprintf(f, ",%.17g", k < n ? policy.controls()[k * nu + i] : NAN);
    for (int i = 0; i < nu * ndx; ++i) std::fprintf(f, ",%.17g", k < n ? policy.gains()[k * nu * ndx + i] : NAN);
    std::fprintf(f, "\n");
  }
  if (std::fclose(f) != 0) throw InputError(path, "", "cannot write the plan here");
}

}  // namespace

void AddPlanCommand(CLI::App& app) {
  struct Options {
    std::string task;
    int iterations = 10;
    int threads = 2;
    int horizon = 0;
    std::string out;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("plan", "Optimise from the task's initial state and print each iteration");
  cmd->add_option("task", options->task, "task file")->required();
  cmd->add_option("--iterations", options->iterations, "iLQG iterations")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", options->threads, "worker threads")->check(CLI::PositiveNumber);
  cmd->add_option("--horizon", options->horizon, "knots (default: the task's)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", options->out, "write the plan: a CSV row per knot of states, controls and gains (%.17g)");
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
    if (!options->out.empty()) {
      Policy policy;
      planner.AllocatePolicy(&policy);
      planner.GetPolicy(&policy);
      WritePlan(options->out, planner.model(), policy);
    }
  });
}

}  // namespace dexmpc
