// Kinematic calibration on the simulated platform: on five seeds of hidden errors, an exploration
// run through the drivers and the motion capture (noise, delay, occlusions, spurious points) and
// its fit find the errors, and the still poses after it the arms' gravity.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/calibration/kinematic_fit.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/experiments/calibration_run.h"
#include "dexmpc/robot/phantom_kinematics.h"
#include "../common/platform_arms.h"

namespace dexmpc {
namespace {

const std::string kTask = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
constexpr double kDeg = std::numbers::pi / 180;

std::vector<ArmCalibration> Nominal() { return NominalCalibrations(testing::PlatformArms()); }

// The true marker in the calibration's frame: the shin's jig error turns it about the shin's axis
// (the calibration holds the shin's offset at 0 and carries that turn in tip_marker).
Eigen::Vector3d TrueMarkerAsCalibrated(const ArmChain& chain, const HiddenErrors& e) {
  const double angle = e.tip_rotation.norm();
  const Eigen::Matrix3d mount =
      angle > 0 ? Eigen::AngleAxisd(angle, e.tip_rotation / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d marker = chain.tip + e.tip_offset + mount * (chain.tip_marker - chain.tip);
  const ArmChainLink& shin = chain.link[2];
  return shin.anchor + AxisRotation<double>(shin.axis, e.jig_error[2]) * (marker - shin.anchor);
}

// The true fingertip centre in the calibration's frame, likewise.
Eigen::Vector3d TrueFingertipAsCalibrated(const ArmChain& chain, const HiddenErrors& e) {
  const ArmChainLink& shin = chain.link[2];
  const Eigen::Vector3d tip = chain.tip + e.tip_offset;
  return shin.anchor + AxisRotation<double>(shin.axis, e.jig_error[2]) * (tip - shin.anchor);
}

// An arm's link moments in m (arm_gravity.h's four: the thigh's own and its shin's mass at the
// shin's joint, along the thigh's x and z; the shin's own), kg m.
ArmGravityMoments LinkMoments(const mjModel* m, const ModelArm& arm) {
  const int thigh = m->dof_bodyid[arm.dof_adr[1]], shin = m->dof_bodyid[arm.dof_adr[2]];
  const auto moment = [&](int body) -> Eigen::Vector3d { return m->body_mass[body] * Eigen::Vector3d(m->body_ipos + 3 * body); };
  const Eigen::Vector3d t = moment(thigh) + m->body_mass[shin] * Eigen::Vector3d(m->body_pos + 3 * shin);
  // the parallelogram's crank turns with the shin's orientation: to gravity, a moment of the shin
  const double crank = arm.crank_numeric >= 0 ? m->numeric_data[m->numeric_adr[arm.crank_numeric]] : 0;
  const Eigen::Vector3d s = moment(shin);
  return {t.x(), t.z(), s.x() + crank, s.z()};
}

TEST(KinematicCalibration, FindsTheHiddenErrorsOfFiveSeeds) {
  const Task task = LoadTask(kTask);
  // the world's arms are not counterbalanced as the planning model's are: what the still poses
  // must find (about 1.7e-3 and 7.5e-3 kg m along the links of a Premium 1.5, with the crank's)
  ModelPtr world = LoadModel(task.world_path);
  const ModelPtr nominal_world = LoadModel(task.world_path);
  const Platform world_platform(world.get(), task.world_path);
  const std::vector<ModelArm>& world_arms = world_platform.arms();
  const std::vector<ModelArm>& planning_arms = task.platform.arms();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    CalibrationRunSettings settings;
    settings.phantom.seed = seed;
    settings.mocap.seed = seed;
    const CalibrationRun run = RecordCalibrationRun(task, task.world_path, settings);
    const KinematicCalibration c = FitKinematics(task.model.get(), task.platform, run.log, Nominal());
    EXPECT_LE(c.iterations, 10);
    EXPECT_NEAR(c.mocap_latency, settings.mocap.latency, 0.3e-3);
    ASSERT_EQ(c.arms.size(), 4u);
    const std::vector<ArmChain> chains = ReadArmChains(task.model.get(), task.platform);
    for (int i = 0; i < 4; ++i) {
      const ArmKinematicCalibration& a = c.arms[i];
      const HiddenErrors& e = run.hidden_errors[i];
      const ArmChain& chain = chains[i];
      SCOPED_TRACE(a.name);
      for (int j = 0; j < 2; ++j) EXPECT_NEAR(a.encoder_offset[j], e.jig_error[j], 0.05 * kDeg) << j;
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.ratio_scale[j], 1 + e.cable_ratio_error[j], 1e-3) << j;
      EXPECT_LT((a.tip_marker - TrueMarkerAsCalibrated(chain, e)).norm(), 0.3e-3);
      // the sphere's centre carries what one marker cannot show, the mounting's tilt: at most
      // 3 degrees over the 15 mm from marker to centre
      EXPECT_LT((a.fingertip - TrueFingertipAsCalibrated(chain, e)).norm(), 1.0e-3);
      EXPECT_LT(a.validation_kinematic_rms, 0.5e-3);
      EXPECT_LT(a.validation_rms, 0.7e-3);  // the mocap's noise, 0.3 mm a coordinate, is 0.52 mm in 3-D
      EXPECT_GT(a.nominal_validation_rms, 2 * a.validation_rms);
      EXPECT_TRUE(a.warnings.empty()) << a.warnings.front();
      EXPECT_GT(a.validation_observations, 1000);
      // the standard deviations are small and not zero where fitted
      EXPECT_GT(a.encoder_offset_std[0], 0);
      EXPECT_LT(a.encoder_offset_std[0], 0.05 * kDeg);
      // the links' gravity beyond the planning model's
      // the seed's arm: the world's, with its hidden dynamics
      WriteArmDynamics(world.get(), world_arms[i], VaryArmDynamics(ReadArmDynamics(nominal_world.get(), world_arms[i]), e.dynamics),
                       task.world_path);
      const ArmGravityMoments world_moments = LinkMoments(world.get(), world_arms[i]);
      const ArmGravityMoments planning_moments = LinkMoments(task.model.get(), planning_arms[i]);
      for (int k = 0; k < kArmGravityMoments; ++k) {
        // held still, the joints' Coulomb friction (0.01 N m, +-30 %) may carry up to 0.013 N m of the
        // weight: 1.3e-3 kg m at g (docs/calibration.md)
        EXPECT_NEAR(a.gravity_moment[k], world_moments[k] - planning_moments[k], 1.3e-3) << "moment " << k;
        EXPECT_GT(a.gravity_moment_std[k], 0) << "moment " << k;
      }
    }
  }
}

TEST(KinematicCalibration, TheFingertipErrorFromTheTruthIsUnderHalfAMillimetre) {
  // the fitted kinematics against the world's true marker, noise-free, over the validation part
  const Task task = LoadTask(kTask);
  CalibrationRunSettings settings;
  settings.phantom.seed = 9;
  settings.mocap.seed = 9;
  const CalibrationRun run = RecordCalibrationRun(task, task.world_path, settings);
  const KinematicCalibration c = FitKinematics(task.model.get(), task.platform, run.log, Nominal());
  ModelPtr calibrated = LoadModel(kTask);
  ApplyToModel(c, calibrated.get(), task.platform, "fitted");
  const std::vector<ArmCalibration> decoding = EncoderCalibrations(c, testing::PlatformArms(), "fitted");
  const std::vector<ArmChain> fitted_chains = ReadArmChains(calibrated.get(), task.platform);
  const std::vector<ArmChain> nominal_chains = ReadArmChains(task.model.get(), task.platform);
  for (int i = 0; i < 4; ++i) {
    const ArmChain& fitted = fitted_chains[i];
    const ArmChain& nominal = nominal_chains[i];
    const HiddenErrors& e = run.hidden_errors[i];
    const ArmCalibration truth = TrueCalibration(testing::PlatformCalibration(i), e, PhantomJigPose());
    double sum = 0, worst = 0;
    int n = 0;
    const double validation_start = run.log.sweep_end - 0.2 * (run.log.sweep_end - run.log.sweep_start);
    for (const EncoderSample& sample : run.log.encoders[i]) {
      if (sample.time < validation_start || sample.time > run.log.sweep_end) continue;
      // the true marker: the true angles (up to a count) through the mounted fingertip
      const JointArray p_true = CountsToAngles(sample.counts, truth);
      const JointArray p_fit = CountsToAngles(sample.counts, decoding[i]);
      const JointArray t_true = ToModelJoints(p_true), t_fit = ToModelJoints(p_fit);
      const double angle = e.tip_rotation.norm();
      const Eigen::Matrix3d mount = Eigen::AngleAxisd(angle, e.tip_rotation / angle).toRotationMatrix();
      const Eigen::Vector3d true_marker = nominal.tip + e.tip_offset + mount * (nominal.tip_marker - nominal.tip);
      const Eigen::Vector3d seen = ShinPointInWorld<double>(nominal, {}, t_true.data(), true_marker);
      const Eigen::Vector3d predicted = ShinPointInWorld<double>(fitted, {}, t_fit.data(), fitted.tip_marker);
      const double error = (seen - predicted).norm();
      sum += error * error, worst = std::max(worst, error), ++n;
    }
    ASSERT_GT(n, 5000);
    EXPECT_LT(std::sqrt(sum / n), 0.5e-3) << i;
    EXPECT_LT(worst, 1.0e-3) << i;
  }
}

TEST(KinematicCalibration, BadRunsAreRefusedOrWarnedAbout) {
  const Task task = LoadTask(kTask);
  const auto error_of = [&](const CalibrationRunSettings& s) -> std::string {
    const CalibrationRun run = RecordCalibrationRun(task, task.world_path, s);
    try {
      FitKinematics(task.model.get(), task.platform, run.log, Nominal());
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  CalibrationRunSettings short_run;
  short_run.exploration.duration = 8;
  std::string e = error_of(short_run);
  EXPECT_NE(e.find("duration: the run's sweep lasted"), std::string::npos) << e;

  CalibrationRunSettings occluded;
  occluded.exploration.duration = 20;
  occluded.occlusions.push_back({0, 100, "arm2_tip_marker"});
  e = error_of(occluded);
  EXPECT_NE(e.find("arm2_tip_marker: labeled in 0 of"), std::string::npos) << e;

  // a yaw that does not move: its ratio cannot be found, and the calibration says so
  CalibrationRunSettings still;
  still.exploration.duration = 20;
  still.exploration.yaw_amplitude = 0;
  const CalibrationRun run = RecordCalibrationRun(task, task.world_path, still);
  const KinematicCalibration c = FitKinematics(task.model.get(), task.platform, run.log, Nominal());
  for (const ArmKinematicCalibration& a : c.arms) {
    ASSERT_FALSE(a.warnings.empty());
    EXPECT_NE(a.warnings.front().find(a.name + " yaw: moved"), std::string::npos) << a.warnings.front();
    EXPECT_NE(a.warnings.front().find("ratio_scale is held at 1"), std::string::npos);
    EXPECT_EQ(a.ratio_scale[0], 1.0);
    EXPECT_EQ(a.ratio_scale_std[0], 0.0);
  }
}

}  // namespace
}  // namespace dexmpc
