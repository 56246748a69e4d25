#include "dexmpc/estimation/marker_noise_learner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dexmpc {

MarkerNoiseLearner::MarkerNoiseLearner(double least_noise, double time_constant, double max_noise)
    : least_noise_(least_noise),
      time_constant_(time_constant),
      max_noise_(max_noise),
      variance_(least_noise * least_noise),
      noise_(least_noise) {
  if (!std::isfinite(time_constant)) throw std::invalid_argument("StateEstimatorSettings: noise_time_constant must be finite");
  if (!std::isfinite(max_noise) || max_noise <= 0) {
    throw std::invalid_argument("StateEstimatorSettings: max_marker_noise must be positive");
  }
}

bool MarkerNoiseLearner::Add(double t, const RigidFit& fit, int num_matched) {
  if (!learning()) return false;
  // n markers in 3D less the pose's 6: the residuals' degrees of freedom.
  const int dof = 3 * num_matched - 6;
  const double variance = fit.rms_residual * fit.rms_residual * num_matched / dof;
  const double tau = time_constant_;
  const double dt = fits_ == 0 ? 0 : std::min(t - time_, 0.1 * tau);
  ++fits_;
  const double weight = std::max(-std::expm1(-dt / tau), 1.0 / fits_);
  variance_ += weight * (variance - variance_);
  time_ = t;
  noise_ = std::clamp(std::sqrt(variance_), least_noise_, std::max(least_noise_, max_noise_));
  return true;
}

}  // namespace dexmpc
