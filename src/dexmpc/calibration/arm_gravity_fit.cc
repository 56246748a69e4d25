#include "dexmpc/calibration/arm_gravity_fit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

constexpr double kRangeEndMargin = 0.2;  // rad

}  // namespace

std::vector<ArmGravityFit> FitArmGravity(const mjModel* m, const std::vector<ModelArm>& arms, const ExplorationLog& log,
                                         const std::vector<ArmCalibration>& encoders) {
  if (log.encoders.size() != arms.size() || encoders.size() != arms.size()) {
    throw InputError("", "arm", "the log or the encoder calibrations have another number of arms than the model");
  }
  if (log.torques.size() != arms.size()) {
    throw InputError("", "torques", "the log has no torques for every arm: the arms' gravity cannot be fitted");
  }
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  std::vector<double> jacobian(3 * m->nv), gravity(m->nv);
  std::vector<ArmGravityFit> fits;
  for (size_t a = 0; a < arms.size(); ++a) {
    const ModelArm& arm = arms[a];
    const std::vector<EncoderSample>& samples = log.encoders[a];
    if (log.torques[a].size() != samples.size()) {
      throw InputError("", arm.name, "the log's torques and encoder samples differ in number");
    }
    std::vector<ArmGravityRegressor> ys;
    std::vector<Eigen::Vector3d> residuals;
    for (const std::array<double, 2>& window : log.still) {
      // the pose's mean angles and torques
      Eigen::Vector3d q = Eigen::Vector3d::Zero(), tau = Eigen::Vector3d::Zero();
      int n = 0;
      // the samples are in time order
      const auto first = std::lower_bound(samples.begin(), samples.end(), window[0],
                                          [](const EncoderSample& s, double t) { return s.time < t; });
      for (size_t i = first - samples.begin(); i < samples.size() && samples[i].time <= window[1]; ++i) {
        q += Eigen::Vector3d(ToModelJoints(CountsToAngles(samples[i].counts, encoders[a])).data());
        tau += Eigen::Vector3d(ToModelTorques(log.torques[a][i]).data());
        ++n;
      }
      if (n == 0) continue;
      q /= n;
      tau /= n;
      // a pose near a joint's range end may lean on its stop (a real arm's, a simulated driver's
      // soft limit), which the torques do not show
      bool near_end = false;
      for (int j = 0; j < kArmJoints; ++j) {
        const int joint = arm.joint[j];
        near_end |= m->jnt_limited[joint] && (q[j] < m->jnt_range[2 * joint] + kRangeEndMargin ||
                                              q[j] > m->jnt_range[2 * joint + 1] - kRangeEndMargin);
      }
      if (near_end) continue;
      for (int j = 0; j < kArmJoints; ++j) d->qpos[arm.qpos_adr[j]] = q[j];
      mj_kinematics(m, d);
      mj_comPos(m, d);
      mj_comVel(m, d);
      mj_rne(m, d, 0, gravity.data());  // at rest: the model's own gravity torques
      Eigen::Vector3d r;
      for (int j = 0; j < kArmJoints; ++j) r[j] = tau[j] - gravity[arm.dof_adr[j]];
      ArmGravityRegressor y;
      ComputeArmGravityRegressor(m, d, arm, jacobian.data(), &y);
      ys.push_back(y);
      residuals.push_back(r);
    }
    ArmGravityFit fit;
    fit.poses = static_cast<int>(ys.size());
    if (fit.poses < kMinStillPoses) {
      fits.push_back(fit);  // too few to fit: none
      continue;
    }
    Eigen::Matrix<double, kArmGravityMoments, kArmGravityMoments> normal = decltype(normal)::Zero();
    Eigen::Matrix<double, kArmGravityMoments, 1> rhs = decltype(rhs)::Zero();
    for (size_t k = 0; k < ys.size(); ++k) {
      normal += ys[k].transpose() * ys[k];
      rhs += ys[k].transpose() * residuals[k];
    }
    const Eigen::LDLT<decltype(normal)> solver(normal);
    const Eigen::Matrix<double, kArmGravityMoments, 1> p = solver.solve(rhs);
    double sum = 0;
    for (size_t k = 0; k < ys.size(); ++k) sum += (residuals[k] - ys[k] * p).squaredNorm();
    const int dof = std::max(1, kArmJoints * fit.poses - kArmGravityMoments);
    fit.residual_rms = std::sqrt(sum / (kArmJoints * fit.poses));
    const auto covariance = solver.solve(decltype(normal)::Identity());
    for (int k = 0; k < kArmGravityMoments; ++k) {
      fit.moments[k] = p[k];
      fit.moments_std[k] = std::sqrt(std::max(0.0, covariance(k, k) * sum / dof));
    }
    fits.push_back(fit);
  }
  return fits;
}

}  // namespace dexmpc
