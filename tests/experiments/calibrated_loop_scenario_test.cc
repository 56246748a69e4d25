// The closed loop on the world with its default hidden kinematic errors: calibrated, lift-drop
// and track come within 1.2x of their figures on a robot without the errors (the same seed, so
// the same noise); uncalibrated, lift-drop drops the object.
#include <gtest/gtest.h>

#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/calibration/kinematic_fit.h"
#include "dexmpc/experiments/calibration_run.h"
#include "../common/world_loop.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

// calibrate: "none" (the errors off), "off" (the errors on, no calibration) or "on" (the errors on,
// calibrated by an exploration run on the same world first)
ScenarioResult RunExperiment(const std::string& name, const std::string& calibrate) {
  Task task = LoadTask(kLift);
  RobotPlantSettings plant_settings;  // seed 1: the hidden errors and the noise
  plant_settings.phantom.random_hidden_errors = calibrate != "none";
  if (calibrate == "on") {
    const CalibrationRun run = RecordCalibrationRun(task, task.world_path, {});
    std::vector<ArmCalibration> nominal;
    for (int i = 0; i < CountArms(task.model.get()); ++i) nominal.push_back(PlatformCalibration(i));
    const KinematicCalibration c = FitKinematics(task.model.get(), task.path, run.log, nominal);
    ApplyToModel(c, task.model.get(), "fitted");
    plant_settings.encoder_calibration = EncoderCalibrations(c, CountArms(task.model.get()), "fitted");
  }
  return RunScenarioOnWorld(task, name, plant_settings);
}

TEST(CalibratedLoop, LiftDropHoldsAsWithoutTheErrors) {
  const ScenarioResult ideal = RunExperiment("lift-drop", "none");
  const ScenarioResult calibrated = RunExperiment("lift-drop", "on");
  EXPECT_TRUE(calibrated.passed) << calibrated.json;
  for (const char* key : {"hold1_rms_mm", "hold2_rms_mm"}) {
    EXPECT_LT(Figure(calibrated, key), 1.2 * Figure(ideal, key)) << key << "\n" << calibrated.json << "\n" << ideal.json;
  }
  const ScenarioResult uncalibrated = RunExperiment("lift-drop", "off");
  EXPECT_GT(Figure(uncalibrated, "error_rms_mm"), 2 * Figure(calibrated, "error_rms_mm")) << uncalibrated.json;
}

TEST(CalibratedLoop, TrackFollowsAsWithoutTheErrors) {
  const ScenarioResult ideal = RunExperiment("track", "none");
  const ScenarioResult calibrated = RunExperiment("track", "on");
  EXPECT_TRUE(calibrated.passed) << calibrated.json;
  EXPECT_LT(Figure(calibrated, "error_rms_mm"), 1.2 * Figure(ideal, "error_rms_mm")) << calibrated.json << "\n" << ideal.json;
}

}  // namespace
}  // namespace dexmpc
