/// \file
/// The gain of a first-order low-pass filter sampled at irregular times: the one formula the
/// encoder filter, the fingertip fusion, the held object's identifications and the bases' filter
/// share.
#pragma once

#include <cmath>
#include <numbers>

namespace dexmpc {

/// The gain a of a first-order low-pass of cutoff `cutoff_hz` (Hz) over a step of `dt` (s):
/// ```
///   x += a (input - x),   a = 1 - exp(-2π f_c dt).
/// ```
/// It is the continuous filter's response over dt to an input held through the step, so it is
/// exact for any dt: n steps of dt move x as one step of n dt. In [0, 1) for a finite cutoff >= 0
/// and dt >= 0; callers decide what a cutoff <= 0 (no filter) or a restart means.
inline double LowPassGain(double cutoff_hz, double dt) { return 1.0 - std::exp(-2 * std::numbers::pi * cutoff_hz * dt); }

/// The same filter given its time constant tau = 1 / (2π f_c) (s): a = 1 - exp(-dt / tau).
inline double LowPassGainOfTimeConstant(double time_constant, double dt) { return 1.0 - std::exp(-dt / time_constant); }

}  // namespace dexmpc
