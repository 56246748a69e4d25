#include "dexmpc/experiments/metrics.h"
#include "dexmpc/core/time_slack.h"

#include <cmath>

#include <mujoco/mujoco.h>

namespace dexmpc {

double HeightError(const RunSample& s) { return s.truth.object_pos[2] - s.target[2]; }

double PlanarError(const RunSample& s) {
  return std::hypot(s.truth.object_pos[0] - s.target[0], s.truth.object_pos[1] - s.target[1]);
}

double Tilt(const RunSample& s) {
  double mat[9];
  mju_quat2Mat(mat, s.truth.object_quat);
  return std::acos(std::clamp(mat[8], -1.0, 1.0));
}

double Yaw(const double quat[4]) {
  double mat[9];
  mju_quat2Mat(mat, quat);
  return std::atan2(mat[3], mat[0]);
}

double YawError(const RunSample& s) {
  double object[9], x_in_target[3];
  mju_quat2Mat(object, s.truth.object_quat);
  const double x_axis[3] = {object[0], object[3], object[6]};
  double target[9];
  mju_quat2Mat(target, s.target_quat);
  mju_mulMatTVec(x_in_target, target, x_axis, 3, 3);
  return std::atan2(x_in_target[1], x_in_target[0]);
}

double EstimatePositionError(const RunSample& s) {
  return std::sqrt(std::pow(s.est_pos[0] - s.truth.object_pos[0], 2) +
                   std::pow(s.est_pos[1] - s.truth.object_pos[1], 2) +
                   std::pow(s.est_pos[2] - s.truth.object_pos[2], 2));
}

double EstimateOrientationError(const RunSample& s) {
  const double dot = std::abs(s.est_quat[0] * s.truth.object_quat[0] + s.est_quat[1] * s.truth.object_quat[1] +
                              s.est_quat[2] * s.truth.object_quat[2] + s.est_quat[3] * s.truth.object_quat[3]);
  return 2 * std::acos(std::min(1.0, dot));
}

double SettleTime(const std::vector<RunSample>& samples, double from, double tolerance, double hold) {
  double candidate = NAN;
  for (const RunSample& s : samples) {
    if (s.time < from - kTimeSlack) continue;
    if (std::abs(HeightError(s)) < tolerance) {
      if (std::isnan(candidate)) candidate = s.time;
      if (s.time - candidate >= hold - kTimeSlack) return candidate;
    } else {
      candidate = NAN;
    }
  }
  return NAN;
}

}  // namespace dexmpc
