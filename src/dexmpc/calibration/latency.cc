#include "dexmpc/calibration/latency.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dexmpc {
namespace {

// More grid samples than this are refused rather than allocated.
constexpr double kMaxGridSamples = 5e7;
// Lags of more steps than this would overflow the lag index.
constexpr double kMaxLagSteps = 1e9;
// signals on the grid, one row per coordinate: rows are contiguous for the dot products.
using GridSignal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// A detrended signal whose RMS is below this fraction of its largest magnitude is flat.
constexpr double kFlatFraction = 1e-10;

LatencyEstimate Failure(LatencyStatus status) {
  LatencyEstimate estimate;
  estimate.status = status;
  return estimate;
}

bool ValidTimes(const Eigen::Ref<const Eigen::VectorXd>& times) {
  if (!times.allFinite()) return false;
  for (Eigen::Index i = 1; i < times.size(); ++i) {
    if (!(times(i) > times(i - 1))) return false;
  }
  return true;
}

bool ValidSettings(const LatencySettings& s) {
  const bool finite = std::isfinite(s.min_lag) && std::isfinite(s.max_lag) &&
                      std::isfinite(s.grid_step) && std::isfinite(s.min_overlap) &&
                      std::isfinite(s.min_correlation);
  return finite && s.grid_step > 0.0 && s.max_lag >= s.min_lag && s.min_overlap >= 0.0 &&
         s.min_correlation <= 1.0 && (s.max_lag - s.min_lag) / s.grid_step < kMaxGridSamples &&
         std::abs(s.min_lag) / s.grid_step < kMaxLagSteps &&
         std::abs(s.max_lag) / s.grid_step < kMaxLagSteps;
}

// Samples a piecewise-linear signal at start + k step for k < count. Times
// (at least 2) must be increasing; grid times are clamped into their range.
GridSignal Resample(const Eigen::Ref<const Eigen::VectorXd>& times,
                    const Eigen::Ref<const Eigen::MatrixXd>& values, double start, double step,
                    Eigen::Index count) {
  GridSignal out(values.rows(), count);
  const Eigen::Index last = times.size() - 1;
  Eigen::Index i = 0;  // the segment [times(i), times(i + 1)] holding the grid time
  for (Eigen::Index k = 0; k < count; ++k) {
    const double t = std::clamp(start + static_cast<double>(k) * step, times(0), times(last));
    while (i + 1 < last && times(i + 1) < t) ++i;
    const double w = (t - times(i)) / (times(i + 1) - times(i));
    out.col(k) = (1.0 - w) * values.col(i) + w * values.col(i + 1);
  }
  return out;
}

// Detrends in place: differences if asked, then the mean of each row removed
// (the correlation removes each window's mean again; this only keeps the
// numbers small). Returns the largest magnitude before detrending.
double Detrended(Detrend detrend, GridSignal* signal) {
  const double magnitude = signal->cwiseAbs().maxCoeff();
  if (detrend == Detrend::kFirstDifference) {
    const Eigen::Index n = signal->cols();
    const GridSignal differences = signal->rightCols(n - 1) - signal->leftCols(n - 1);
    *signal = differences;
  }
  signal->colwise() -= signal->rowwise().mean();
  return magnitude;
}

}  // namespace

std::string_view LatencyStatusName(LatencyStatus status) {
  switch (status) {
    case LatencyStatus::kOk:
      return "ok";
    case LatencyStatus::kInvalidInput:
      return "invalid input";
    case LatencyStatus::kTooShort:
      return "too short";
    case LatencyStatus::kFlatSignal:
      return "flat signal";
    case LatencyStatus::kPeakAtLagLimit:
      return "peak at lag limit";
    case LatencyStatus::kWeakCorrelation:
      return "weak correlation";
  }
  return "unknown";
}

LatencyEstimate EstimateLatency(const Eigen::Ref<const Eigen::VectorXd>& times_a,
                                const Eigen::Ref<const Eigen::MatrixXd>& values_a,
                                const Eigen::Ref<const Eigen::VectorXd>& times_b,
                                const Eigen::Ref<const Eigen::MatrixXd>& values_b,
                                const LatencySettings& settings) {
  if (!ValidSettings(settings) || values_a.rows() < 1 || values_a.rows() != values_b.rows() ||
      values_a.cols() != times_a.size() || values_b.cols() != times_b.size() ||
      !ValidTimes(times_a) || !ValidTimes(times_b) || !values_a.allFinite() ||
      !values_b.allFinite()) {
    return Failure(LatencyStatus::kInvalidInput);
  }
  if (times_a.size() < 2 || times_b.size() < 2) return Failure(LatencyStatus::kTooShort);

  // lags on the grid, one beyond each end so a peak at a limit can be refined.
  const double step = settings.grid_step;
  const int lag_low = static_cast<int>(std::ceil(settings.min_lag / step - 1e-9)) - 1;
  const int lag_high = static_cast<int>(std::floor(settings.max_lag / step + 1e-9)) + 1;
  const int num_lags = lag_high - lag_low + 1;

  // B on the grid t_k = start + k step where A(t_k - lag) exists for every lag.
  const double start = std::max(times_b(0), times_a(0) + lag_high * step);
  const double end =
      std::min(times_b(times_b.size() - 1), times_a(times_a.size() - 1) + lag_low * step);
  if (!(end - start >= settings.min_overlap) || end - start < 3.0 * step) {
    return Failure(LatencyStatus::kTooShort);
  }
  if ((end - start) / step + num_lags > kMaxGridSamples) {
    return Failure(LatencyStatus::kInvalidInput);
  }
  const Eigen::Index count = static_cast<Eigen::Index>(std::floor((end - start) / step)) + 1;
  // A on s_j = start - lag_high step + j step, so A(t_k - lag step) = a(k + lag_high - lag).
  GridSignal a =
      Resample(times_a, values_a, start - lag_high * step, step, count + lag_high - lag_low);
  GridSignal b = Resample(times_b, values_b, start, step, count);
  const double magnitude_a = Detrended(settings.detrend, &a);
  const double magnitude_b = Detrended(settings.detrend, &b);
  const Eigen::Index length = b.cols();
  const double n = static_cast<double>(length);

  // variances are sums of squares of mean-free windows (times length).
  const auto flat_below = [n](double magnitude) {
    const double rms = kFlatFraction * magnitude;
    return n * rms * rms;
  };
  const Eigen::VectorXd sum_b = b.rowwise().sum();
  const double variance_b = b.squaredNorm() - sum_b.squaredNorm() / n;
  if (!(variance_b > flat_below(magnitude_b))) return Failure(LatencyStatus::kFlatSignal);

  std::vector<double> correlation(num_lags, 0.0);
  bool any_varies = false;
  for (int lag = lag_low; lag <= lag_high; ++lag) {
    const auto window = a.middleCols(lag_high - lag, length);
    double covariance = 0.0;
    double variance_a = 0.0;
    for (Eigen::Index axis = 0; axis < a.rows(); ++axis) {
      const double sum_a = window.row(axis).sum();
      covariance += window.row(axis).dot(b.row(axis)) - sum_a * sum_b(axis) / n;
      variance_a += window.row(axis).squaredNorm() - sum_a * sum_a / n;
    }
    if (!(variance_a > flat_below(magnitude_a))) continue;
    any_varies = true;
    correlation[lag - lag_low] = covariance / std::sqrt(variance_a * variance_b);
  }
  if (!any_varies) return Failure(LatencyStatus::kFlatSignal);

  // the best lag within [min_lag, max_lag]; the outer lags only refine it.
  const auto first = correlation.begin() + 1;
  const auto last = correlation.end() - 1;
  const int best = static_cast<int>(std::max_element(first, last) - correlation.begin());
  LatencyEstimate estimate;
  estimate.num_samples = static_cast<int>(length);
  const double below = correlation[best - 1];
  const double peak = correlation[best];
  const double above = correlation[best + 1];
  if ((best == 1 && below > peak) || (best == num_lags - 2 && above > peak)) {
    estimate.status = LatencyStatus::kPeakAtLagLimit;
    estimate.delay = best == 1 ? settings.min_lag : settings.max_lag;
    estimate.peak_correlation = peak;
    return estimate;
  }
  // vertex of the parabola through the three values around the peak.
  const double curvature = below - 2.0 * peak + above;
  const double offset =
      curvature < 0.0 ? std::clamp(0.5 * (below - above) / curvature, -0.5, 0.5) : 0.0;
  estimate.delay = (lag_low + best + offset) * step;
  estimate.peak_correlation = std::clamp(peak - 0.25 * (below - above) * offset, -1.0, 1.0);
  estimate.status = estimate.peak_correlation >= settings.min_correlation
                        ? LatencyStatus::kOk
                        : LatencyStatus::kWeakCorrelation;
  return estimate;
}

LatencyEstimate EstimateScalarLatency(const Eigen::Ref<const Eigen::VectorXd>& times_a,
                                      const Eigen::Ref<const Eigen::VectorXd>& values_a,
                                      const Eigen::Ref<const Eigen::VectorXd>& times_b,
                                      const Eigen::Ref<const Eigen::VectorXd>& values_b,
                                      const LatencySettings& settings) {
  return EstimateLatency(times_a, values_a.transpose(), times_b, values_b.transpose(), settings);
}

}  // namespace dexmpc
