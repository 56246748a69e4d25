#include "dexmpc/robot/encoder_filter.h"

#include <stdexcept>

#include "dexmpc/core/low_pass.h"

namespace dexmpc {

EncoderFilter::EncoderFilter(const ArmCalibration& calibration, const EncoderFilterSettings& settings)
    : calibration_(calibration), settings_(settings) {
  if (std::isnan(settings.velocity_cutoff_hz)) throw std::invalid_argument("EncoderFilterSettings: velocity_cutoff_hz is NaN");
  if (!(settings.max_sample_gap > 0)) throw std::invalid_argument("EncoderFilterSettings: max_sample_gap must be > 0");
}

void EncoderFilter::Reset() {
  samples_ = 0;
  time_ = 0;
  angles_ = {};
  velocities_ = {};
}

InputStatus EncoderFilter::Add(const EncoderSample& sample) {
  if (!std::isfinite(sample.time)) return InputStatus::kNonFinite;
  if (samples_ > 0) {
    if (sample.time < time_) return InputStatus::kOutOfOrder;
    if (sample.time == time_) return InputStatus::kDuplicate;
  }
  const JointArray angles = CountsToAngles(sample.counts, calibration_);
  if (samples_ > 0) {
    const double dt = sample.time - time_;
    const bool restart = samples_ == 1 || dt > settings_.max_sample_gap;
    const double a = restart || settings_.velocity_cutoff_hz <= 0
                         ? 1.0
                         : LowPassGain(settings_.velocity_cutoff_hz, dt);
    for (int j = 0; j < kArmJoints; ++j) velocities_[j] += a * ((angles[j] - angles_[j]) / dt - velocities_[j]);
  }
  angles_ = angles;
  time_ = sample.time;
  ++samples_;
  return InputStatus::kAccepted;
}

}  // namespace dexmpc
