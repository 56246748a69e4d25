#include "dexmpc/robot/pd_controller.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {

PdSettings PlatformPdSettings(int arm) {
  PdSettings settings;
  settings.calibration = PlatformCalibration(arm);
  if (arm == 3) settings.kd = {0.9, 0.9, 0.18};
  return settings;
}

PdController::PdController(const PdSettings& settings) : settings_(settings) {
  for (int j = 0; j < kArmJoints; ++j) {
    if (!(settings.kd[j] >= 0)) throw std::invalid_argument("PdSettings: kd must be >= 0");
    if (!(settings.calibration[j].CountsPerRadian() > 0)) {
      throw std::invalid_argument("PdSettings: counts per radian must be > 0");
    }
  }
  if (!(settings.kp_ratio >= 0)) throw std::invalid_argument("PdSettings: kp_ratio must be >= 0");
}

void PdController::Reset() {
  has_sample_ = false;
  last_time_ = 0;
  angles_ = {};
  velocities_ = {};
}

MotorCommand PdController::Update(const EncoderSample& sample, const JointTarget& target) {
  const JointArray angles = CountsToAngles(sample.counts, settings_.calibration);
  if (!has_sample_) {
    angles_ = angles;
    velocities_ = {};
    last_time_ = sample.time;
    has_sample_ = true;
  } else if (sample.time > last_time_) {
    // finite difference, then a first-order low-pass (exact discretisation for this dt)
    const double dt = sample.time - last_time_;
    const double alpha = settings_.velocity_cutoff_hz > 0
                             ? 1.0 - std::exp(-2 * std::numbers::pi * settings_.velocity_cutoff_hz * dt)
                             : 1.0;
    for (int j = 0; j < kArmJoints; ++j) {
      const double raw = (angles[j] - angles_[j]) / dt;
      velocities_[j] += alpha * (raw - velocities_[j]);
    }
    angles_ = angles;
    last_time_ = sample.time;
  }

  const JointArray p_des = ToPhantomJoints(target.position);
  const JointArray v_des = ToPhantomJoints(target.velocity);
  const JointArray tau_ff = ToPhantomTorques(target.torque);
  MotorCommand command;
  command.time = sample.time;
  for (int j = 0; j < kArmJoints; ++j) {
    const double kd = settings_.kd[j];
    const double kp = settings_.kp_ratio * kd;
    command.torque[j] = kp * (p_des[j] - angles_[j]) + kd * (v_des[j] - velocities_[j]) +
                        settings_.feedforward_scale * tau_ff[j];
  }
  return command;
}

JointArray PdController::model_angles() const { return ToModelJoints(angles_); }

JointArray PdController::model_velocities() const { return ToModelJoints(velocities_); }

}  // namespace dexmpc
