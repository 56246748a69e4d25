/// \file
/// The cameras' marker noise, learnt from the object's pose fits: each fit's squared residuals
/// over its degrees of freedom (3 n - 6 for n markers) is one sample of the noise's variance,
/// averaged over time_constant seconds (the plain mean of the first fits, until they span it; then
/// exponential, a fit after a long occlusion weighing as one a tenth of the time constant after
/// the last). The noise reported is the root of that average, clamped to
/// [least_noise, max(least_noise, max_noise)]: the labeling's gates and the poses' covariance
/// assume at least least_noise, and what is learnt counts up to max_noise. One thread; no
/// allocation.
#pragma once

#include <cstdint>

#include "dexmpc/estimation/procrustes.h"

namespace dexmpc {

class MarkerNoiseLearner {
 public:
  /// least_noise, max_noise: m; time_constant: s (<= 0: nothing is learnt, the noise stays
  /// least_noise). Throws std::invalid_argument (naming StateEstimatorSettings' fields) for a
  /// non-finite time constant or a max_noise that is not positive and finite.
  MarkerNoiseLearner(double least_noise, double time_constant, double max_noise);

  bool learning() const { return time_constant_ > 0; }
  /// Averages in the fit of num_matched markers (at least 3) at time t (s, not decreasing).
  /// Returns false, and learns nothing, when not learning().
  bool Add(double t, const RigidFit& fit, int num_matched);
  /// The noise assumed now (m).
  double noise() const { return noise_; }

 private:
  double least_noise_, time_constant_, max_noise_;
  double variance_;   // learnt noise, squared (m^2)
  double time_ = 0;   // of the last fit averaged in
  int64_t fits_ = 0;  // fits averaged in
  double noise_;
};

}  // namespace dexmpc
