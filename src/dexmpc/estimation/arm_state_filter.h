// One arm's joint state from its encoders: counts -> Phantom angles (a calibration, normally the
// nominal one) -> model joints θ = T p (phantom_kinematics.h); velocities by low-pass filtered
// finite differences.
//
// Per sample k (Phantom convention, times t_k strictly increasing):
//   p_k = (counts_k - zero + c) / counts_per_radian, c = 0.5 when center_quantization (the
//         encoder floors, so the angle lies in [count, count + 1) counts: the middle is unbiased)
//   r_k = (p_k - p_{k-1}) / (t_k - t_{k-1})                          raw finite difference
//   v_k = v_{k-1} + a (r_k - v_{k-1}),  a = dt / (velocity_time_constant + dt)
// (v starts at the first difference). A gap longer than max_sample_gap restarts the velocity at
// the difference over the gap. The state at time `now` is p + v * min(now - t_k, max_extrapolation)
// (no extrapolation backwards), mapped to the model joints with T.
#pragma once

#include <Eigen/Core>

#include "dexmpc/estimation/input_status.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

struct ArmStateFilterSettings {
  double velocity_time_constant = 0.01;  // time constant of the velocity low-pass (s)
  double max_sample_gap = 0.05;          // a longer gap between samples restarts the velocity (s)
  double max_extrapolation = 0.002;      // positions are carried forward by at most this (s)
  bool center_quantization = true;       // add half a count (the encoders floor)
};

class ArmStateFilter {
 public:
  // Throws std::invalid_argument naming a bad setting or calibration.
  explicit ArmStateFilter(const ArmCalibration& calibration, const ArmStateFilterSettings& settings = {});

  // kNonFinite for a non-finite time, kOutOfOrder for a time before the previous sample's,
  // kDuplicate for the same time (the sample was read twice); otherwise kAccepted.
  InputStatus Add(const EncoderSample& sample);

  bool has_sample() const { return num_samples_ > 0; }
  double sample_time() const { return time_; }  // of the newest sample

  // Model-convention joint positions and velocities at `now`. Zero before the first sample.
  void Estimate(double now, Eigen::Vector3d* model_positions, Eigen::Vector3d* model_velocities) const;

  // The newest sample's angles and filtered velocities, Phantom convention.
  const Eigen::Vector3d& phantom_positions() const { return angles_; }
  const Eigen::Vector3d& phantom_velocities() const { return velocities_; }

  void Reset();

 private:
  ArmCalibration calibration_;
  ArmStateFilterSettings settings_;
  int num_samples_ = 0;
  double time_ = 0;
  Eigen::Vector3d angles_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocities_ = Eigen::Vector3d::Zero();
};

}  // namespace dexmpc
