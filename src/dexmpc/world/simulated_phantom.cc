#include "dexmpc/world/simulated_phantom.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dexmpc/robot/phantom_kinematics.h"
#include "dexmpc/core/time_slack.h"

namespace dexmpc {
namespace {

double Clamp(double value, double limit) { return std::clamp(value, -limit, limit); }

}  // namespace

HiddenErrors RandomHiddenErrors(std::mt19937* rng, const HiddenErrorBounds& bounds) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  std::normal_distribution<double> normal;
  const auto vector_up_to = [&](double length) {
    Eigen::Vector3d direction;
    do {
      direction = Eigen::Vector3d(normal(*rng), normal(*rng), normal(*rng));
    } while (direction.norm() < 1e-9);
    return Eigen::Vector3d(direction.normalized() * length * fraction(*rng));
  };
  HiddenErrors errors;
  for (int j = 0; j < kArmJoints; ++j) {
    errors.jig_error[j] = bounds.jig_error * unit(*rng);
    errors.cable_ratio_error[j] = bounds.cable_ratio_error * unit(*rng);
  }
  errors.tip_offset = vector_up_to(bounds.tip_offset);
  errors.tip_rotation = vector_up_to(bounds.tip_rotation);
  return errors;
}

ArmDynamicsErrors RandomDynamicsErrors(std::mt19937* rng, const ArmDynamicsErrorBounds& b) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ArmDynamicsErrors e;
  for (int k = 0; k < kArmJoints; ++k) {
    e.mass[k] = b.mass * unit(*rng);
    e.com[k] = b.com * unit(*rng);
    e.inertia[k] = b.inertia * unit(*rng);
    e.armature[k] = b.armature * unit(*rng);
    e.damping[k] = b.damping * unit(*rng);
    e.frictionloss[k] = b.frictionloss * unit(*rng);
    e.torque_limit[k] = b.torque_limit * unit(*rng);
  }
  e.crank_moment = b.crank_moment * unit(*rng);
  return e;
}

ArmCalibration TrueCalibration(const ArmCalibration& nominal, const HiddenErrors& errors, const JointArray& jig) {
  // counts = floor((p - jig - jig_error) * cpr_true) + jig * cpr_nominal + zero_nominal
  ArmCalibration calibration = nominal;
  for (int j = 0; j < kArmJoints; ++j) {
    const double cpr_nominal = nominal[j].CountsPerRadian();
    calibration[j].cable_ratio *= 1 + errors.cable_ratio_error[j];
    calibration[j].zero_counts +=
        jig[j] * cpr_nominal - (jig[j] + errors.jig_error[j]) * calibration[j].CountsPerRadian();
  }
  return calibration;
}

SimulatedPhantom::SimulatedPhantom(SimulatedWorld* world, const SimulatedPhantomSettings& settings)
    : world_(world), settings_(settings) {
  const int n = world_->num_arms();
  const auto check_size = [n](size_t size, const char* what) {
    if (size != 0 && static_cast<int>(size) != n) {
      throw std::invalid_argument(std::string("SimulatedPhantomSettings: ") + what +
                                  " must be empty or have one entry per arm");
    }
  };
  check_size(settings.calibration.size(), "calibration");
  check_size(settings.hidden_errors.size(), "hidden_errors");
  if (!(settings.sample_period > 0)) {
    throw std::invalid_argument("SimulatedPhantomSettings: sample_period must be > 0");
  }
  sample_steps_ = std::max(1, static_cast<int>(std::lround(settings.sample_period / world_->timestep())));

  std::mt19937 rng(settings.seed);
  const mjModel* m = world_->model();
  arms_.resize(n);
  for (int i = 0; i < n; ++i) {
    ArmState& arm = arms_[i];
    arm.nominal = settings.calibration.empty() ? NominalCalibration(world_->arm(i).phantom) : settings.calibration[i];
    if (!settings.hidden_errors.empty()) {
      arm.hidden = settings.hidden_errors[i];
    } else if (settings.random_hidden_errors) {
      arm.hidden = RandomHiddenErrors(&rng, settings.hidden_error_bounds);
    }
    arm.true_calibration = TrueCalibration(arm.nominal, arm.hidden, settings.jig);
    world_->MountFingertip(i, arm.hidden.tip_offset, arm.hidden.tip_rotation);
    arm.torque_limit = PhantomTorqueLimit(world_->arm(i).phantom);
    for (int j = 0; j < kArmJoints; ++j) {
      const int joint = world_->arm(i).joint[j];
      arm.limited[j] = m->jnt_limited[joint];
      arm.range_low[j] = m->jnt_range[2 * joint];
      arm.range_high[j] = m->jnt_range[2 * joint + 1];
    }
  }
  // the dynamics, drawn after every arm's kinematic errors
  for (int i = 0; i < n; ++i) {
    ArmState& arm = arms_[i];
    if (settings.hidden_errors.empty() && settings.random_hidden_errors) {
      arm.hidden.dynamics = RandomDynamicsErrors(&rng, settings.hidden_error_bounds.dynamics);
    }
    for (int j = 0; j < kArmJoints; ++j) arm.torque_limit[j] *= 1 + arm.hidden.dynamics.torque_limit[j];
    // (against the model's own, not cumulative; an arm without errors keeps the model's bit for bit)
    const ArmDynamics& nominal = world_->arm(i).nominal_dynamics;
    const ArmDynamics dynamics = arm.hidden.dynamics == ArmDynamicsErrors{} ? nominal : VaryArmDynamics(nominal, arm.hidden.dynamics);
    if (!(world_->arm_dynamics(i) == dynamics)) world_->SetArmDynamics(i, dynamics);
  }
}

bool SimulatedPhantom::ReadEncoders(int arm, EncoderSample* out) {
  const ArmState& state = arms_.at(arm);
  if (!state.has_sample) return false;
  *out = state.sample;
  return true;
}

bool SimulatedPhantom::ReadAppliedTorques(int arm, JointArray* out) {
  const ArmState& state = arms_.at(arm);
  if (!state.has_sample) return false;
  *out = state.status.torque;
  return true;
}

bool SimulatedPhantom::ZeroEncoders(int i, const JointArray& angles) {
  ArmState& arm = arms_.at(i);
  JointArray held;
  for (int j = 0; j < kArmJoints; ++j) held[j] = angles[j] + arm.hidden.jig_error[j];
  world_->SetArmState(i, ToModelJoints(held), {0, 0, 0});
  arm.true_calibration = TrueCalibration(arm.nominal, arm.hidden, angles);
  return true;
}

void SimulatedPhantom::SendCommand(int arm, const MotorCommand& command) {
  ArmState& state = arms_.at(arm);
  for (double tau : command.torque) {
    if (!std::isfinite(tau)) {
      ++state.status.rejected_commands;
      return;
    }
  }
  state.command = command;
  state.has_command = true;
  // a stamp from the future would keep a command fresh forever: age it from its receipt at most
  state.command_stamp = std::isfinite(command.time) ? std::min(command.time, time()) : time();
}

void SimulatedPhantom::Sense() {
  const int64_t step = std::llround(world_->time() / world_->timestep());
  if (step == last_sample_step_ || step % sample_steps_ != 0) return;
  last_sample_step_ = step;
  for (int i = 0; i < num_arms(); ++i) {
    ArmState& arm = arms_[i];
    arm.sample.time = world_->time();
    arm.sample.counts = AnglesToCounts(ToPhantomJoints(world_->ArmPositions(i)), arm.true_calibration);
    arm.has_sample = true;
  }
}

void SimulatedPhantom::Actuate() {
  for (int i = 0; i < num_arms(); ++i) world_->SetArmTorques(i, ToModelTorques(Drive(i)));
}

JointArray SimulatedPhantom::Drive(int i) {
  ArmState& arm = arms_[i];
  ArmDriveStatus& status = arm.status;
  const SimulatedPhantomSettings& s = settings_;
  const JointArray theta = world_->ArmPositions(i);
  const JointArray theta_dot = world_->ArmVelocities(i);
  const JointArray p_dot = ToPhantomJoints(theta_dot);

  // 1. the command, or the watchdog's damping
  // (a nanosecond of slack: the world's clock is a sum of timesteps)
  status.watchdog = !arm.has_command || time() - arm.command_stamp > s.watchdog_timeout + kTimeSlack;
  JointArray tau;
  for (int j = 0; j < kArmJoints; ++j) {
    tau[j] = status.watchdog ? -s.watchdog_damping[j] * p_dot[j] : arm.command.torque[j];
  }

  // 2. saturation; 3. velocity limit
  for (int j = 0; j < kArmJoints; ++j) {
    tau[j] = Clamp(tau[j], arm.torque_limit[j]);
    const double excess = std::abs(p_dot[j]) - s.velocity_limit;
    status.velocity_limited[j] = excess > 0;
    if (excess > 0) {
      const double direction = p_dot[j] > 0 ? 1.0 : -1.0;
      if (tau[j] * direction > 0) tau[j] = 0;
      tau[j] -= direction * s.velocity_damping[j] * excess;
    }
  }

  // 4. soft limits on the model joints, where the ranges are
  JointArray tau_model = ToModelTorques(tau);
  bool any_soft = false;
  for (int j = 0; j < kArmJoints; ++j) {
    status.soft_limited[j] = false;
    if (!arm.limited[j]) continue;
    const double margin = std::min(s.soft_limit_margin, 0.25 * (arm.range_high[j] - arm.range_low[j]));
    if (!(margin > 0)) continue;
    const double upper = theta[j] - (arm.range_high[j] - margin);
    const double lower = (arm.range_low[j] + margin) - theta[j];
    if (upper > 0) {
      if (tau_model[j] > 0) tau_model[j] *= std::max(0.0, 1 - upper / margin);
      tau_model[j] -= s.soft_limit_stiffness * upper + s.soft_limit_damping[j] * std::max(theta_dot[j], 0.0);
      status.soft_limited[j] = any_soft = true;
    } else if (lower > 0) {
      if (tau_model[j] < 0) tau_model[j] *= std::max(0.0, 1 - lower / margin);
      tau_model[j] += s.soft_limit_stiffness * lower + s.soft_limit_damping[j] * std::max(-theta_dot[j], 0.0);
      status.soft_limited[j] = any_soft = true;
    }
  }
  // (outside the soft zones the torques pass bit for bit)
  if (any_soft) tau = ToPhantomTorques(tau_model);

  // 5. what the motors can do
  for (int j = 0; j < kArmJoints; ++j) {
    status.saturated[j] = std::abs(tau[j]) >= arm.torque_limit[j];
    tau[j] = Clamp(tau[j], arm.torque_limit[j]);
  }
  status.torque = tau;
  return tau;
}

}  // namespace dexmpc
