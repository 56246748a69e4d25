#include "dexmpc/estimation/arm_state_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {

ArmStateFilter::ArmStateFilter(const ArmCalibration& calibration, const ArmStateFilterSettings& settings)
    : settings_(settings), encoders_(calibration, settings.encoders) {
  if (!std::isfinite(settings_.max_extrapolation) || settings_.max_extrapolation < 0.0) {
    throw std::invalid_argument("ArmStateFilterSettings: max_extrapolation must be >= 0");
  }
  for (int j = 0; j < kArmJoints; ++j) {
    const double cpr = calibration[j].CountsPerRadian();
    if (!std::isfinite(cpr) || cpr <= 0.0 || !std::isfinite(calibration[j].zero_counts)) {
      throw std::invalid_argument("ArmStateFilter: joint " + std::to_string(j) +
                                  " has no valid calibration (counts per radian must be positive)");
    }
  }
}

void ArmStateFilter::Estimate(double now, Eigen::Vector3d* model_positions,
                              Eigen::Vector3d* model_velocities) const {
  if (!encoders_.has_sample()) {
    model_positions->setZero();
    model_velocities->setZero();
    return;
  }
  const double ahead =
      std::isfinite(now) ? std::clamp(now - encoders_.time(), 0.0, settings_.max_extrapolation) : 0.0;
  const Eigen::Vector3d angles = phantom_positions(), velocities = phantom_velocities();
  *model_positions = ToModelJoints(Eigen::Vector3d(angles + ahead * velocities));
  *model_velocities = ToModelJoints(velocities);
}

}  // namespace dexmpc
