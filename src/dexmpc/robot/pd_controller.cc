#include "dexmpc/robot/pd_controller.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {

PdSettings NominalPdSettings(PhantomModel model) {
  PdSettings settings;
  settings.calibration = NominalCalibration(model);
  if (model == PhantomModel::kPremium15) settings.kd = {0.9, 0.9, 0.18};
  return settings;
}

std::vector<PdSettings> NominalPdSettings(const std::vector<ModelArm>& arms) {
  std::vector<PdSettings> settings;
  for (const ModelArm& arm : arms) settings.push_back(NominalPdSettings(arm.phantom));
  return settings;
}

PdController::PdController(const PdSettings& settings)
    : settings_(settings), encoders_(settings.calibration, EncoderFilterSettings{.velocity_cutoff_hz = settings.velocity_cutoff_hz}) {
  for (int j = 0; j < kArmJoints; ++j) {
    if (!(settings.kd[j] >= 0)) throw std::invalid_argument("PdSettings: kd must be >= 0");
    if (!(settings.calibration[j].CountsPerRadian() > 0)) {
      throw std::invalid_argument("PdSettings: counts per radian must be > 0");
    }
  }
  if (!(settings.kp_ratio >= 0)) throw std::invalid_argument("PdSettings: kp_ratio must be >= 0");
}

void PdController::Reset() { encoders_.Reset(); }

MotorCommand PdController::Update(const EncoderSample& sample, const JointTarget& target) {
  encoders_.Add(sample);
  const JointArray& angles = encoders_.angles();
  const JointArray& velocities = encoders_.velocities();
  const JointArray p_des = ToPhantomJoints(target.position);
  const JointArray v_des = ToPhantomJoints(target.velocity);
  const JointArray tau_ff = ToPhantomTorques(target.torque);
  MotorCommand command;
  command.time = sample.time;
  for (int j = 0; j < kArmJoints; ++j) {
    const double kd = settings_.kd[j];
    const double kp = settings_.kp_ratio * kd;
    command.torque[j] = kp * (p_des[j] - angles[j]) + kd * (v_des[j] - velocities[j]) +
                        settings_.feedforward_scale * tau_ff[j];
  }
  return command;
}

JointArray PdController::model_angles() const { return ToModelJoints(angles()); }

JointArray PdController::model_velocities() const { return ToModelJoints(velocities()); }

}  // namespace dexmpc
