// Online identification of the held object in the closed loop on the world: a 300 g object where
// the planning model says 200 g. The estimator's mass (from the drivers' torques) reaches 10% of
// the world's within 2 s of the fingers holding it, the planner plans with it, and the object is
// held; with the identification off the planner keeps the model's mass.
#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/experiments/robot_plant.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
constexpr double kWorldMass = 0.3;

struct LiftRun {
  std::vector<RunSample> samples;
  double planner_mass = NAN;
};

LiftRun Lift(bool identify) {
  const Task task = LoadTask(kLift);
  std::unique_ptr<Scenario> scenario = MakeScenario("lift-drop");
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 2);
  Agent agent(&planner, AgentSettings{});
  RobotPlantSettings plant_settings = ExactlyCalibratedRobot();
  plant_settings.world.object_mass = kWorldMass;
  plant_settings.estimator.identify_mass = identify;
  RobotPlant plant(task, task.world_path, plant_settings);
  ClosedLoopSettings settings;
  settings.duration = 4.0;  // lift and hold
  ClosedLoop loop(task, &plant, &agent, settings);
  loop.Run([&](double t, ClosedLoop& l) { scenario->Script(t, l); });
  return {loop.samples(), planner.object_mass()};
}

TEST(HeldMass, IdentifiedWithinTenPercentInTwoSecondsOfHolding) {
  const LiftRun run = Lift(true);
  // the estimate appears min_held after the hold began
  const double min_held = HeldObjectMassSettings{}.min_held;
  double held_from = NAN;
  for (const RunSample& s : run.samples) {
    if (std::isfinite(s.est_object_mass)) {
      held_from = s.time - min_held;
      break;
    }
  }
  ASSERT_TRUE(std::isfinite(held_from)) << "the mass was never identified";
  EXPECT_LT(held_from, 1.5);
  int checked = 0;
  for (const RunSample& s : run.samples) {
    if (s.time < held_from + 2.0) continue;
    EXPECT_NEAR(s.est_object_mass, kWorldMass, 0.1 * kWorldMass) << "at " << s.time << " s";
    EXPECT_GT(s.truth.object_pos[2], 0.09) << "dropped at " << s.time << " s";
    ++checked;
  }
  EXPECT_GT(checked, 50);
  EXPECT_NEAR(run.planner_mass, kWorldMass, 0.1 * kWorldMass);
}

TEST(HeldMass, OffKeepsTheModelsMass) {
  const LiftRun run = Lift(false);
  for (const RunSample& s : run.samples) EXPECT_TRUE(std::isnan(s.est_object_mass));
  EXPECT_EQ(run.planner_mass, 0.2);
}

}  // namespace
}  // namespace dexmpc
