/// \file
/// One arm's encoder counts as Phantom joint angles and velocities: the one decoding that the PD
/// controller (whose filter the in-process plant's true-state path reads) and the estimator
/// share, each with its own cutoff.
///
/// Per sample k (times t_k strictly increasing):
/// ```
///   p_k = CountsToAngles(counts_k)                      the middle of the count (encoder_model.h),
///                                                        the decoding the calibrations fit to
///   r_k = (p_k - p_{k-1}) / (t_k - t_{k-1})             the raw finite difference
///   v_k = v_{k-1} + a (r_k - v_{k-1}),  a = 1 - exp(-2π f_c dt)   a first-order low-pass, exact for
///                                                        this dt (core/low_pass.h; f_c <= 0: none,
///                                                        v = r)
/// ```
/// v starts at the first difference, and a gap longer than max_sample_gap restarts it there. No
/// allocation.
#pragma once

#include <cmath>

#include "dexmpc/core/input_status.h"
#include "dexmpc/core/arm_joints.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

struct EncoderFilterSettings {
  double velocity_cutoff_hz = 100;  ///< of the velocity low-pass; <= 0: none
  double max_sample_gap = 0.05;     ///< a longer gap between samples restarts the velocity (s)
};

class EncoderFilter {
 public:
  /// Throws std::invalid_argument for a NaN cutoff or a gap that is not positive.
  explicit EncoderFilter(const ArmCalibration& calibration, const EncoderFilterSettings& settings = {});

  /// kNonFinite for a non-finite time, kOutOfOrder for a time before the previous sample's,
  /// kDuplicate for the same time (the sample was read twice): the state is then unchanged.
  InputStatus Add(const EncoderSample& sample);

  bool has_sample() const { return samples_ > 0; }
  double time() const { return time_; }  ///< the newest sample's
  /// Phantom convention; zero before the first sample (velocities: before the second).
  const JointArray& angles() const { return angles_; }
  const JointArray& velocities() const { return velocities_; }
  const ArmCalibration& calibration() const { return calibration_; }

  void Reset();

 private:
  ArmCalibration calibration_;
  EncoderFilterSettings settings_;
  int samples_ = 0;
  double time_ = 0;
  JointArray angles_{}, velocities_{};
};

}  // namespace dexmpc
