// Online identification of the held object in the closed loop on the world (its arms'
// gravity calibrated), one property at a time against the planning model's 200 g, 35 mm object:
//  - a 300 g object: the estimator's mass (from the drivers' torques) reaches 5% of the world's
//    within 2 s of the fingers holding it;
//  - an object 2.5 mm larger in radius (lip included): the estimator's change (from the
//    fingertips' distance to the axis) comes within 0.5 mm of the world's in 2 s of holding;
// the planner plans with each, and the object is held; with the identification off the planner
// keeps the model's value. The distributed system's hub identifies the mass as well, from the
// torques the drivers report with their encoder samples.
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/calibration/kinematic_fit.h"
#include "dexmpc/experiments/calibration_run.h"
#include "dexmpc/experiments/distributed_plant.h"
#include "dexmpc/experiments/robot_plant.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
constexpr double kWorldMass = 0.3;
constexpr double kWorldRadiusChange = 0.0025;

struct LiftRun {
  std::vector<RunSample> samples;
  double planner_mass = NAN;
  double planner_radius_change = NAN;
};

// The robot's calibration (its hidden errors off): the torques the arms apply carry their own
// weight, which the planning model's counterbalanced arms do not have, until the calibration's
// still poses measure it (arm_gravity_fit.h); uncalibrated, a 300 g object reads 5-8 % heavy.
const KinematicCalibration& RobotCalibration() {
  static const KinematicCalibration calibration = [] {
    const Task task = LoadTask(kLift);
    CalibrationRunSettings run_settings;
    run_settings.phantom.random_hidden_errors = false;
    const CalibrationRun run = RecordCalibrationRun(task, task.world_path, run_settings);
    return FitKinematics(task.model.get(), task.platform, run.log, NominalCalibrations(task.platform.arms()));
  }();
  return calibration;
}

// Lift and hold for 4 s on a world and an estimator set up by `configure`, planned on the
// calibrated model; in one process, or on the distributed system's nodes.
LiftRun Lift(const std::function<void(RobotPlantSettings*)>& configure, bool distributed = false) {
  Task task = LoadTask(kLift);
  ApplyToModel(RobotCalibration(), task.model.get(), task.platform, "calibration");
  std::unique_ptr<Scenario> scenario = MakeScenario("lift-drop");
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 2);
  Agent agent(&planner, AgentSettings{});
  RobotPlantSettings plant_settings = ExactlyCalibratedRobot();
  configure(&plant_settings);
  std::unique_ptr<Plant> plant;
  if (distributed) {
    plant = std::make_unique<DistributedPlant>(task, task.world_path, DistributedPlantSettings{plant_settings, {}});
  } else {
    plant = std::make_unique<RobotPlant>(task, task.world_path, plant_settings);
  }
  ClosedLoopSettings settings;
  settings.duration = 4.0;
  ClosedLoop loop(task, plant.get(), &agent, settings);
  loop.Run([&](double t, ClosedLoop& l) { scenario->Script(t, l); });
  return {loop.samples(), planner.object_mass(), planner.object_radius_change()};
}

// The time the object first rose 1 cm above where it rested (the estimator's test of a hold).
double LiftedAt(const LiftRun& run) {
  for (const RunSample& s : run.samples) {
    if (s.truth.object_pos[2] > run.samples.front().truth.object_pos[2] + 0.01) return s.time;
  }
  return NAN;
}

// From 2 s after the lift: `value` of every sample within `tolerance` of `expected`, the object
// never dropped.
void ExpectIdentifiedFromTwoSecondsOfHolding(const LiftRun& run, double RunSample::*value, double expected,
                                             double tolerance) {
  const double lifted = LiftedAt(run);
  ASSERT_TRUE(std::isfinite(lifted)) << "never lifted";
  EXPECT_LT(lifted, 1.0);
  int checked = 0;
  for (const RunSample& s : run.samples) {
    if (s.time < lifted + 2.0) continue;
    EXPECT_NEAR(s.*value, expected, tolerance) << "at " << s.time << " s";
    EXPECT_GT(s.truth.object_pos[2], 0.09) << "dropped at " << s.time << " s";
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(HeldMass, IdentifiedWithinFivePercentInTwoSecondsOfHolding) {
  const LiftRun run = Lift([](RobotPlantSettings* s) { s->world.object_mass = kWorldMass; });
  ExpectIdentifiedFromTwoSecondsOfHolding(run, &RunSample::est_object_mass, kWorldMass, 0.05 * kWorldMass);
  EXPECT_NEAR(run.planner_mass, kWorldMass, 0.05 * kWorldMass);
}

TEST(HeldMass, TheDistributedHubIdentifiesItWithinFivePercent) {
  const LiftRun run = Lift([](RobotPlantSettings* s) { s->world.object_mass = kWorldMass; }, true);
  ExpectIdentifiedFromTwoSecondsOfHolding(run, &RunSample::est_object_mass, kWorldMass, 0.05 * kWorldMass);
  EXPECT_NEAR(run.planner_mass, kWorldMass, 0.05 * kWorldMass);
}

TEST(HeldMass, OffKeepsTheModelsMass) {
  const LiftRun run = Lift([](RobotPlantSettings* s) {
    s->world.object_mass = kWorldMass;
    s->estimator.identify_mass = false;
  });
  for (const RunSample& s : run.samples) EXPECT_TRUE(std::isnan(s.est_object_mass));
  EXPECT_EQ(run.planner_mass, 0.2);
}

TEST(HeldRadius, IdentifiedWithinHalfAMillimetreInTwoSecondsOfHolding) {
  const LiftRun run = Lift([](RobotPlantSettings* s) { s->world.object_radius_delta = kWorldRadiusChange; });
  ExpectIdentifiedFromTwoSecondsOfHolding(run, &RunSample::est_object_radius_change, kWorldRadiusChange, 0.0005);
  EXPECT_NEAR(run.planner_radius_change, kWorldRadiusChange, 0.0005);
}

TEST(HeldRadius, OffKeepsTheModelsRadius) {
  const LiftRun run = Lift([](RobotPlantSettings* s) {
    s->world.object_radius_delta = kWorldRadiusChange;
    s->estimator.identify_radius = false;
  });
  for (const RunSample& s : run.samples) EXPECT_TRUE(std::isnan(s.est_object_radius_change));
  EXPECT_EQ(run.planner_radius_change, 0);
}

}  // namespace
}  // namespace dexmpc
