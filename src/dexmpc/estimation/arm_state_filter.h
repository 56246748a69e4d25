/// \file
/// One arm's joint state from its encoders, for the estimator: the robot's EncoderFilter
/// (robot/encoder_filter.h: counts -> Phantom angles at the middle of their count, velocities by
/// low-pass filtered finite differences, the same decoding as the PD controller's), carried to
/// `now` and mapped to the model joints θ = T p (phantom_kinematics.h):
///   the state at `now` is p + v * min(now - t_k, max_extrapolation) (no extrapolation backwards).
#pragma once

#include <Eigen/Core>

#include "dexmpc/core/input_status.h"
#include "dexmpc/robot/encoder_filter.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

struct ArmStateFilterSettings {
  /// the velocity low-pass (a 10 ms time constant) and the gap that restarts it
  EncoderFilterSettings encoders{.velocity_cutoff_hz = 16, .max_sample_gap = 0.05};
  double max_extrapolation = 0.002;  ///< positions are carried forward by at most this (s)
};

class ArmStateFilter {
 public:
  /// Throws std::invalid_argument naming a bad setting or calibration.
  explicit ArmStateFilter(const ArmCalibration& calibration, const ArmStateFilterSettings& settings = {});

  /// kNonFinite for a non-finite time, kOutOfOrder for a time before the previous sample's,
  /// kDuplicate for the same time (the sample was read twice); otherwise kAccepted.
  InputStatus Add(const EncoderSample& sample) { return encoders_.Add(sample); }

  bool has_sample() const { return encoders_.has_sample(); }
  double sample_time() const { return encoders_.time(); }  ///< of the newest sample

  /// Model-convention joint positions and velocities at `now`. Zero before the first sample.
  void Estimate(double now, Eigen::Vector3d* model_positions, Eigen::Vector3d* model_velocities) const;

  /// The newest sample's angles and filtered velocities, Phantom convention.
  Eigen::Vector3d phantom_positions() const { return Eigen::Vector3d(encoders_.angles().data()); }
  Eigen::Vector3d phantom_velocities() const { return Eigen::Vector3d(encoders_.velocities().data()); }

  void Reset() { encoders_.Reset(); }

 private:
  ArmStateFilterSettings settings_;
  EncoderFilter encoders_;
};

}  // namespace dexmpc
