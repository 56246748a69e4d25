// The closed loop on the world with its default hidden kinematic errors: calibrated, lift-drop
// and track come within 1.2x of their figures on robots without the errors (the same seeds, so
// the same noise), as means over three seeds (a single run near its figure is chaotic);
// uncalibrated, lift-drop fails.
#include <map>

#include <gtest/gtest.h>

#include "../common/world_loop.h"
#include "dexmpc/calibration/kinematic_fit.h"
#include "dexmpc/experiments/calibration_run.h"
#include "dexmpc/robot/arm_chain.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
constexpr unsigned kSeeds[] = {1, 2, 3};

// Each seed's robot calibrated once: an exploration run on its world, fitted.
const KinematicCalibration& CalibrationOf(unsigned seed) {
  static std::map<unsigned, KinematicCalibration> calibrations;
  if (!calibrations.count(seed)) {
    const Task task = LoadTask(kLift);
    CalibrationRunSettings run_settings;
    run_settings.phantom.seed = seed;
    run_settings.mocap.seed = seed;
    const CalibrationRun run = RecordCalibrationRun(task, task.world_path, run_settings);
    const std::vector<ArmCalibration> nominal = NominalCalibrations(FindArms(task.model.get(), task.path));
    calibrations[seed] = FitKinematics(task.model.get(), task.path, run.log, nominal);
  }
  return calibrations[seed];
}

enum class Robot { kWithoutErrors, kCalibrated, kUncalibrated };

double ErrorRms(const std::string& name, unsigned seed, Robot robot) {
  Task task = LoadTask(kLift);
  RobotPlantSettings plant_settings;
  plant_settings.phantom.seed = seed;
  plant_settings.mocap.seed = seed;
  plant_settings.phantom.random_hidden_errors = robot != Robot::kWithoutErrors;
  if (robot == Robot::kCalibrated) {
    const KinematicCalibration& c = CalibrationOf(seed);
    ApplyToModel(c, task.model.get(), "fitted");
    plant_settings.encoder_calibration = EncoderCalibrations(c, FindArms(task.model.get(), task.path), "fitted");
  }
  const ScenarioResult r = RunScenarioOnWorld(task, name, plant_settings);
  if (robot != Robot::kUncalibrated) {
    EXPECT_TRUE(r.passed) << "seed " << seed << ": " << r.text();
  }
  return Figure(r, "error_rms_mm");
}

void ExpectCalibratedWithin20Percent(const std::string& name) {
  double ideal = 0, calibrated = 0;
  for (unsigned seed : kSeeds) {
    ideal += ErrorRms(name, seed, Robot::kWithoutErrors) / std::size(kSeeds);
    calibrated += ErrorRms(name, seed, Robot::kCalibrated) / std::size(kSeeds);
  }
  EXPECT_LT(calibrated, 1.2 * ideal) << name << ": calibrated " << calibrated << " mm, without errors " << ideal << " mm";
}

TEST(CalibratedLoop, LiftDropHoldsAsWithoutTheErrors) {
  ExpectCalibratedWithin20Percent("lift-drop");
  // and without the calibration the errors make it fail (seed 1 drops the object)
  EXPECT_GT(ErrorRms("lift-drop", 1, Robot::kUncalibrated), 10.0);
}

TEST(CalibratedLoop, TrackFollowsAsWithoutTheErrors) { ExpectCalibratedWithin20Percent("track"); }

}  // namespace
}  // namespace dexmpc
