// The closed loop on the world with its default hidden kinematic errors: calibrated, lift-drop
// and track come within 1.2x of their figures on robots without the errors (the same seeds, so
// the same noise), as means over seeds; uncalibrated, lift-drop misses by far more.
//
// A single lift-drop's hold is chaotic: the same calibration read back from its file (17 digits)
// instead of kept in memory moved a seed's hold RMS from 0.73 to 1.45 mm, and seeds' ratios of
// calibrated to error-free range over 0.6-2.0. Over three seeds the mean's ratio ranged 1.0-1.4x,
// so lift-drop's mean takes twelve: 1.03x with the fits read back from files, 1.19x with them in
// memory, as here (docs/calibration.md: the margin is thin). With the error-free track at 1.1 mm
// its seeds' ratios range 0.94-1.38 (files), and three seeds' mean runs 1.21-1.26x, so track
// takes twelve too: 1.15x with the fits read back from files.
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "../common/world_loop.h"
#include "dexmpc/calibration/kinematic_fit.h"
#include "dexmpc/experiments/calibration_run.h"
#include "dexmpc/robot/arm_chain.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
constexpr unsigned kSeeds[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};

// Each seed's robot calibrated once: an exploration run on its world, fitted.
const KinematicCalibration& CalibrationOf(unsigned seed) {
  static std::map<unsigned, KinematicCalibration> calibrations;
  if (!calibrations.count(seed)) {
    const Task task = LoadTask(kLift);
    CalibrationRunSettings run_settings;
    run_settings.phantom.seed = seed;
    run_settings.mocap.seed = seed;
    const CalibrationRun run = RecordCalibrationRun(task, task.world_path, run_settings);
    const std::vector<ArmCalibration> nominal = NominalCalibrations(task.platform.arms());
    calibrations[seed] = FitKinematics(task.model.get(), task.platform, run.log, nominal);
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
    ApplyToModel(c, task.model.get(), task.platform, "fitted");
    plant_settings.encoder_calibration = EncoderCalibrations(c, task.platform.arms(), "fitted");
  }
  const ScenarioResult r = RunScenarioOnWorld(task, name, plant_settings);
  if (robot != Robot::kUncalibrated) {
    EXPECT_TRUE(r.passed) << "seed " << seed << ": " << r.text();
  }
  return Figure(r, "error_rms_mm");
}

template <size_t N>
double MeanErrorRms(const std::string& name, const unsigned (&seeds)[N], Robot robot) {
  double mean = 0;
  for (unsigned seed : seeds) mean += ErrorRms(name, seed, robot) / N;
  return mean;
}

// Returns the calibrated mean.
template <size_t N>
double ExpectCalibratedWithin20Percent(const std::string& name, const unsigned (&seeds)[N]) {
  const double ideal = MeanErrorRms(name, seeds, Robot::kWithoutErrors);
  const double calibrated = MeanErrorRms(name, seeds, Robot::kCalibrated);
  std::printf("%s over %zu seeds: calibrated %.3f mm, without errors %.3f mm\n", name.c_str(), N, calibrated, ideal);
  EXPECT_LT(calibrated, 1.2 * ideal) << name << ": calibrated " << calibrated << " mm, without errors " << ideal << " mm";
  return calibrated;
}

TEST(CalibratedLoop, LiftDropHoldsAsWithoutTheErrors) {
  const double calibrated = ExpectCalibratedWithin20Percent("lift-drop", kSeeds);
  // and without the calibration the errors cost far more: seeds 1-3 hold 3-7 mm RMS
  constexpr unsigned kUncalibratedSeeds[] = {1, 2, 3};
  const double uncalibrated = MeanErrorRms("lift-drop", kUncalibratedSeeds, Robot::kUncalibrated);
  std::printf("lift-drop uncalibrated over seeds 1-3: %.3f mm\n", uncalibrated);
  EXPECT_GT(uncalibrated, 2 * calibrated) << "uncalibrated " << uncalibrated << " mm, calibrated " << calibrated << " mm";
}

TEST(CalibratedLoop, TrackFollowsAsWithoutTheErrors) { ExpectCalibratedWithin20Percent("track", kSeeds); }

}  // namespace
}  // namespace dexmpc
