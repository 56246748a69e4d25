#include "dexmpc/estimation/arm_state_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {

ArmStateFilter::ArmStateFilter(const ArmCalibration& calibration, const ArmStateFilterSettings& settings)
    : calibration_(calibration), settings_(settings) {
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!non_negative(settings_.velocity_time_constant) || !non_negative(settings_.max_extrapolation) ||
      !std::isfinite(settings_.max_sample_gap) || settings_.max_sample_gap <= 0.0) {
    throw std::invalid_argument(
        "ArmStateFilterSettings: velocity_time_constant and max_extrapolation must be >= 0, "
        "max_sample_gap > 0");
  }
  for (int j = 0; j < kArmJoints; ++j) {
    const double cpr = calibration_[j].CountsPerRadian();
    if (!std::isfinite(cpr) || cpr <= 0.0 || !std::isfinite(calibration_[j].zero_counts)) {
      throw std::invalid_argument("ArmStateFilter: joint " + std::to_string(j) +
                                  " has no valid calibration (counts per radian must be positive)");
    }
  }
}

void ArmStateFilter::Reset() {
  num_samples_ = 0;
  time_ = 0;
  angles_.setZero();
  velocities_.setZero();
}

InputStatus ArmStateFilter::Add(const EncoderSample& sample) {
  if (!std::isfinite(sample.time)) return InputStatus::kNonFinite;
  if (num_samples_ > 0) {
    if (sample.time < time_) return InputStatus::kOutOfOrder;
    if (sample.time == time_) return InputStatus::kDuplicate;
  }
  const double half = settings_.center_quantization ? 0.5 : 0.0;
  Eigen::Vector3d angles;
  for (int j = 0; j < kArmJoints; ++j) {
    const EncoderCalibration& c = calibration_[j];
    angles[j] = (static_cast<double>(sample.counts[j]) - c.zero_counts + half) / c.CountsPerRadian();
  }
  if (num_samples_ > 0) {
    const double dt = sample.time - time_;
    const Eigen::Vector3d raw = (angles - angles_) / dt;
    if (num_samples_ == 1 || dt > settings_.max_sample_gap) {
      velocities_ = raw;
    } else {
      const double a = dt / (settings_.velocity_time_constant + dt);
      velocities_ += a * (raw - velocities_);
    }
  }
  angles_ = angles;
  time_ = sample.time;
  ++num_samples_;
  return InputStatus::kAccepted;
}

void ArmStateFilter::Estimate(double now, Eigen::Vector3d* model_positions,
                              Eigen::Vector3d* model_velocities) const {
  if (num_samples_ == 0) {
    model_positions->setZero();
    model_velocities->setZero();
    return;
  }
  const double ahead = std::isfinite(now) ? std::clamp(now - time_, 0.0, settings_.max_extrapolation) : 0.0;
  *model_positions = ToModelJoints(Eigen::Vector3d(angles_ + ahead * velocities_));
  *model_velocities = ToModelJoints(velocities_);
}

}  // namespace dexmpc
