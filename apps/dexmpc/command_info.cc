// dexmpc info TASK: a task's model, cost terms and planner settings.
#include <cstdio>
#include <memory>
#include <vector>

#include "apps/dexmpc/commands.h"
#include "dexmpc/planners/ilqg/settings.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

void AddInfoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Print a task's model, cost and planner settings");
  auto path = std::make_shared<std::string>();
  cmd->add_option("task", *path, "task file")->required();
  cmd->callback([path] {
    const Task task = LoadTask(*path);
    const mjModel* m = task.model.get();
    const IlqgSettings s = ReadIlqgSettings(m, *path);
    std::printf("task %s\n", path->c_str());
    std::printf("  world model: %s\n", task.world_path.c_str());
    std::printf("  nq %d  nv %d  nu %d  na %d  nsensordata %d  nmocap %d  timestep %g s\n", m->nq, m->nv,
                m->nu, m->na, m->nsensordata, m->nmocap, m->opt.timestep);
    if (const std::vector<ModelArm>& arms = task.platform.arms(); !arms.empty()) {
      std::printf("arms (%zu):", arms.size());
      for (const ModelArm& arm : arms) {
        std::printf("  %s %s (controls %d-%d)", arm.name.c_str(), PhantomModelName(arm.phantom).c_str(), arm.actuator[0],
                    arm.actuator[kArmJoints - 1]);
      }
      std::printf("\n");
    }
    std::printf("cost terms (%d):\n", task.cost.num_terms());
    for (const CostTerm& t : task.cost.terms()) {
      std::printf("  %-10s weight %-8g norm %-12s p %-8g dim %d  [%s]\n", t.name.c_str(), t.weight,
                  NormName(t.norm), t.p, t.dim(), t.description.c_str());
    }
    std::printf("planner settings:\n");
    std::printf("  horizon %d  timestep %g s  iterations %d\n", s.horizon,
                s.timestep > 0 ? s.timestep : m->opt.timestep, s.iterations);
    std::printf("  regularization init %g min %g max %g factor %g\n", s.regularization_init,
                s.regularization_min, s.regularization_max, s.regularization_factor);
    std::printf("  line search %d steps down to 10^%g, accept ratio %g\n", s.line_search_steps,
                s.line_search_min_exponent, s.accept_ratio);
    std::printf("  derivatives: %s differences, eps %g\n", s.fd_centered ? "centred" : "forward",
                s.fd_epsilon);
  });
}

}  // namespace dexmpc
