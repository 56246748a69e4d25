/// \file
/// Estimation of the delay between two recordings of the same motion, such as a
/// fingertip position from the encoders (A) and from motion capture (B), by
/// normalized cross-correlation on a common uniform time grid.
#pragma once

#include <string_view>

#include <Eigen/Core>

namespace dexmpc {

/// Why a delay estimate succeeded or failed.
enum class LatencyStatus {
  kOk,               ///< delay is valid
  kInvalidInput,     ///< sizes differ, times not strictly increasing, non-finite values, bad settings
  kTooShort,         ///< the signals overlap (after lags) for less than min_overlap
  kFlatSignal,       ///< a signal does not vary over the overlap (after detrending)
  kPeakAtLagLimit,   ///< the correlation still rises beyond min_lag or max_lag
  kWeakCorrelation,  ///< the peak correlation is below min_correlation
};

/// A short lowercase name for the status, such as "too short".
std::string_view LatencyStatusName(LatencyStatus status);

/// What is removed from both signals before correlating, so that a constant
/// offset between them (e.g. of coordinate frames) does not bias the estimate.
enum class Detrend {
  kRemoveMean,       ///< positions minus their mean over the correlated window
  kFirstDifference,  ///< grid-step differences (velocities), minus their mean
};

struct LatencySettings {
  /// The lags tried, in seconds: B is assumed to lag A by between these.
  double min_lag = 0.0;
  double max_lag = 0.1;
  /// Step of the common resampling grid and of the lags, in seconds.
  double grid_step = 0.001;
  Detrend detrend = Detrend::kFirstDifference;
  /// Shortest stretch of time, in seconds, over which both signals must overlap
  /// at every lag.
  double min_overlap = 1.0;
  /// Smallest peak correlation accepted as a match.
  double min_correlation = 0.2;
};

struct LatencyEstimate {
  LatencyStatus status = LatencyStatus::kInvalidInput;
  /// The delay d in seconds such that B(t) ~ A(t - d). Set also for
  /// kPeakAtLagLimit (the limit) and kWeakCorrelation (the weak peak); 0 otherwise.
  double delay = 0.0;
  /// Normalized cross-correlation at the peak, in [-1, 1], summed over axes: the
  /// sum of the axes' covariances over the square root of the product of the
  /// sums of their variances, so axes weigh by how much they move.
  double peak_correlation = 0.0;
  /// Grid samples in the correlated window.
  int num_samples = 0;

  bool ok() const { return status == LatencyStatus::kOk; }
};

/// Estimates how long signal B lags signal A. Column i of values_a is the value
/// (1 to any number of coordinates, e.g. a position) at times_a(i); likewise for
/// B, with the same number of rows. Times are in seconds, strictly increasing,
/// and need not be uniform nor aligned between A and B. Both signals are
/// linearly interpolated onto a grid of step grid_step where they overlap,
/// detrended, and correlated at every lag on the grid from min_lag to max_lag;
/// the best lag is refined by a parabola through the peak and its neighbours.
/// Failures are reported through status, never thrown.
LatencyEstimate EstimateLatency(const Eigen::Ref<const Eigen::VectorXd>& times_a,
                                const Eigen::Ref<const Eigen::MatrixXd>& values_a,
                                const Eigen::Ref<const Eigen::VectorXd>& times_b,
                                const Eigen::Ref<const Eigen::MatrixXd>& values_b,
                                const LatencySettings& settings = {});

/// As above for signals of one coordinate.
LatencyEstimate EstimateScalarLatency(const Eigen::Ref<const Eigen::VectorXd>& times_a,
                                      const Eigen::Ref<const Eigen::VectorXd>& values_a,
                                      const Eigen::Ref<const Eigen::VectorXd>& times_b,
                                      const Eigen::Ref<const Eigen::VectorXd>& values_b,
                                      const LatencySettings& settings = {});

}  // namespace dexmpc
