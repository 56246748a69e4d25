#include "dexmpc/estimation/base_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dexmpc/core/low_pass.h"
#include "dexmpc/estimation/rotation.h"

namespace dexmpc {

BaseFilter::BaseFilter(const Eigen::Vector3d& nominal_position,
                       const Eigen::Quaterniond& nominal_orientation, const BaseFilterSettings& settings)
    : settings_(settings), position_(nominal_position), orientation_(nominal_orientation.normalized()) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(settings_.time_constant) || !positive(settings_.move_position_threshold) ||
      !positive(settings_.move_angle_threshold) || settings_.move_frames < 1) {
    throw std::invalid_argument(
        "BaseFilterSettings: time_constant and move thresholds must be positive, move_frames >= 1");
  }
}

BaseFilter::Update BaseFilter::Add(double time, const Eigen::Vector3d& position,
                                   const Eigen::Quaterniond& orientation) {
  const Eigen::Quaterniond q = orientation.normalized();
  const auto restart = [&] {
    position_ = position;
    orientation_ = q;
    time_ = start_time_ = time;
    num_averaged_ = 1;
    off_count_ = 0;
    return Update::kStarted;
  };
  if (!seen_) {
    seen_ = true;
    return restart();
  }
  const auto near = [&](const Eigen::Vector3d& p, const Eigen::Quaterniond& r) {
    return (position - p).norm() <= settings_.move_position_threshold &&
           AngleBetween(r, q) <= settings_.move_angle_threshold;
  };
  if (!near(position_, orientation_)) {
    off_count_ = off_count_ > 0 && near(off_position_, off_orientation_) ? off_count_ + 1 : 1;
    off_position_ = position;
    off_orientation_ = q;
    if (off_count_ >= settings_.move_frames) {
      ++num_moves_;
      return restart();
    }
    return Update::kMoveSuspected;
  }
  off_count_ = 0;
  const double dt = std::max(time - time_, 0.0);
  ++num_averaged_;
  const double w = std::max(1.0 / num_averaged_, LowPassGainOfTimeConstant(settings_.time_constant, dt));
  position_ += w * (position - position_);
  orientation_ = orientation_.slerp(w, q).normalized();
  time_ = time;
  return Update::kAveraged;
}

}  // namespace dexmpc
