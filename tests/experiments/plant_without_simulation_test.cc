// The seam: a plant without a simulation (as on real hardware) runs the closed loop and its
// targets; it logs no truth; a script that needs the simulation (a push) is an error naming it.
#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/experiments/torque_plant.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

// The controller's side of a plant and nothing more: its world is hidden.
class HardwarePlant : public Plant {
 public:
  explicit HardwarePlant(const Task& task) : world_(task) {}
  double time() const override { return world_.time(); }
  double control_period() const override { return world_.control_period(); }
  void Observe(PlannerState* state) override { world_.Observe(state); }
  void Step(const Policy* policy) override { world_.Step(policy); }
  const double* applied_controls() const override { return world_.applied_controls(); }

 private:
  TorquePlant world_;
};

TEST(PlantWithoutSimulation, RunsTheLoopAndRefusesScriptedPushes) {
  const Task task = LoadTask(kLift);
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 1);
  Agent agent(&planner, AgentSettings{});
  HardwarePlant plant(task);
  ASSERT_EQ(plant.simulation(), nullptr);
  ClosedLoopSettings settings;
  settings.duration = 0.1;
  ClosedLoop loop(task, &plant, &agent, settings);
  std::unique_ptr<Scenario> lift = MakeScenario("lift-drop");
  loop.Run([&](double t, ClosedLoop& l) { lift->Script(t, l); });
  ASSERT_FALSE(loop.samples().empty());
  EXPECT_FALSE(loop.samples().back().truth.has_object);  // no truth to log
  EXPECT_GT(loop.updates().size(), 0u);

  ClosedLoop again(task, &plant, &agent, settings);
  std::unique_ptr<Scenario> push = MakeScenario("push");
  try {
    again.Run([&](double t, ClosedLoop& l) { push->Script(t, l); });
    FAIL() << "a push without a simulation";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("push"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("needs a simulated world"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dexmpc
