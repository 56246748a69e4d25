// The dynamics fit on a synthetic excitation run: the motion is the trajectory itself, the torques
// the regressor's with known parameters plus noise; the fit must find the parameters again.
#include "dexmpc/calibration/dynamics_fit.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/core/model.h"
#include "dexmpc/robot/phantom_kinematics.h"
#include "dexmpc/task/task.h"

namespace dexmpc {
namespace {

const std::string kTask = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
const std::string kWorld = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/world.xml";

// A log of every arm following the fit and validation trajectories exactly (positions read as
// encoder counts), each sample's torque the world model's for that motion plus white noise.
ExcitationLog SyntheticLog(const mjModel* world, const Platform& platform, const ExcitationSettings& s, double noise, unsigned seed) {
  ExcitationLog log;
  log.period = s.period;
  log.encoders.resize(platform.num_arms());
  log.torques.resize(platform.num_arms());
  const FourierTrajectory fit(s, s.seed), validation(s, s.seed + 1);
  DataPtr d = MakeData(world);
  std::mt19937 rng(seed);
  std::normal_distribution<double> white(0, noise);
  const double dt = 0.001;
  log.fit = {0, s.fit_periods * s.period};
  log.validation = {log.fit.end + s.period, log.fit.end + s.period + s.validation_periods * s.period};
  for (const ModelArm& arm : platform.arms()) {
    const ArmCalibration calibration = NominalCalibration(arm.phantom);
    const ArmDynamicsParameters pi = ArmDynamicsParametersOf(world, arm);
    for (const auto& [window, trajectory] : {std::pair{log.fit, &fit}, std::pair{log.validation, &validation}}) {
      const int n = static_cast<int>(std::lround((window.end - window.start) / dt));
      for (int step = 0; step < n; ++step) {
        const double t = window.start + step * dt;
        JointArray q, v, ahead, behind, unused;
        trajectory->Evaluate(t - window.start, 1, 0, &q, &v);
        trajectory->Evaluate(t - window.start + 1e-4, 1, 0, &unused, &ahead);
        trajectory->Evaluate(t - window.start - 1e-4, 1, 0, &unused, &behind);
        JointArray a;
        for (int j = 0; j < 3; ++j) a[j] = (ahead[j] - behind[j]) / 2e-4;
        for (int j = 0; j < 3; ++j) d->qpos[arm.qpos_adr[j]] = q[j];
        mj_kinematics(world, d.get());
        const Eigen::Vector3d tau = ComputeArmDynamicsRegressor(world, d.get(), arm, v, a) * pi;
        JointArray noisy;
        for (int j = 0; j < 3; ++j) noisy[j] = tau[j] + white(rng);
        log.encoders[arm.index].push_back({t, AnglesToCounts(ToPhantomJoints(q), calibration)});
        log.torques[arm.index].push_back(ToPhantomTorques(noisy));
      }
    }
  }
  return log;
}

TEST(DynamicsFit, RecoversKnownParametersFromANoisySyntheticRun) {
  // the world model's arms, their torques with 10 mN m of noise a sample (the PD's own, about)
  const Task task = LoadTask(kTask);
  const ModelPtr world = LoadModel(kWorld);
  const Platform platform(world.get(), kWorld);
  const ExcitationSettings settings;
  const ExcitationLog log = SyntheticLog(world.get(), platform, settings, 0.01, 7);
  const std::vector<ArmDynamicsFit> fits = FitArmDynamics(task.model.get(), task.platform, log, NominalCalibrations(task.platform.arms()));
  ASSERT_EQ(fits.size(), 4u);
  for (const int index : {0, 3}) {
    const ArmDynamicsFit& f = fits[index];
    SCOPED_TRACE(f.name);
    const Eigen::VectorXd truth = f.base.Of(ArmDynamicsParametersOf(world.get(), platform.arm(index)));
    for (int j = 0; j < 3; ++j) EXPECT_GT(f.variance_explained[j], 0.99) << j;
    int well_determined = 0;
    for (int k = 0; k < f.base.size(); ++k) {
      std::printf("  %-40s %12.5g %12.5g  std %10.3g\n", f.base.Definition(k).substr(0, 40).c_str(), truth[k], f.value[k], f.std[k]);
      // within four standard deviations
      EXPECT_NEAR(f.value[k], truth[k], 4 * f.std[k]) << f.base.Definition(k);
      // and within 5 % where the run determines it to 1.5 % (5 % is then over three deviations)
      if (f.std[k] < 0.015 * std::abs(truth[k])) {
        ++well_determined;
        EXPECT_NEAR(f.value[k], truth[k], 0.05 * std::abs(truth[k])) << f.base.Definition(k);
      }
    }
    // the yaw's Coulomb friction, the crank and the shin's pitch inertia at least
    EXPECT_GE(well_determined, 4);
  }
}

}  // namespace
}  // namespace dexmpc
