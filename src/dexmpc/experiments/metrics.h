/// \file
/// Figures of merit computed from a run's samples (world truth).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "dexmpc/core/time_slack.h"
#include "dexmpc/experiments/run_log.h"

namespace dexmpc {

/// The object's height error |z - target z| at a sample.
double HeightError(const RunSample& s);
/// The object's planar distance to the target at a sample.
double PlanarError(const RunSample& s);
/// The tilt of the object's axis from vertical, in radians.
double Tilt(const RunSample& s);
/// The heading of an orientation's x axis about the vertical, in (-pi, pi] rad: the yaw of an
/// upright body.
double Yaw(const double quat[4]);
/// The object's yaw from the target's, in (-pi, pi] rad: the heading of the object's x axis in the
/// target's frame (what the rotation task's yaw term measures).
double YawError(const RunSample& s);
/// Distance between the estimated and true object position.
double EstimatePositionError(const RunSample& s);
/// Angle between the estimated and true object orientation, in radians.
double EstimateOrientationError(const RunSample& s);

/// The first sample time at or after `from` from which the height error stays below `tolerance`
/// for `hold` seconds; NaN if never.
double SettleTime(const std::vector<RunSample>& samples, double from, double tolerance, double hold);

/// Root mean square and maximum of f over the samples with time in [t0, t1).
template <typename F>
void WindowStats(const std::vector<RunSample>& samples, double t0, double t1, F&& f, double* rms,
                 double* max) {
  double sum = 0, peak = 0;
  int n = 0;
  for (const RunSample& s : samples) {
    if (s.time < t0 - kTimeSlack || s.time >= t1 - kTimeSlack) continue;
    const double v = f(s);
    sum += v * v;
    peak = std::max(peak, std::abs(v));
    ++n;
  }
  *rms = n ? std::sqrt(sum / n) : 0.0;
  *max = peak;
}

}  // namespace dexmpc
