#include "dexmpc/robot/command_limits.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dexmpc {
namespace {

// x clamped to [lo, hi]; *bound set when it was outside (x itself, to the bit, when inside).
double Within(double x, double lo, double hi, bool* bound) {
  if (x < lo) {
    *bound = true;
    return lo;
  }
  if (x > hi) {
    *bound = true;
    return hi;
  }
  return x;
}

}  // namespace

void CheckCommandLimitSettings(const CommandLimitSettings& s) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("CommandLimitSettings: " + what); };
  if (!(s.range_margin >= 0)) fail("range_margin must be >= 0");
  for (int j = 0; j < kArmJoints; ++j) {
    if (!(s.position_low[j] + s.range_margin < s.position_high[j] - s.range_margin)) {
      fail("joint " + std::to_string(j) + ": position_low + range_margin must be below position_high - range_margin");
    }
    if (!(s.velocity_damping[j] >= 0)) fail("velocity_damping must be >= 0");
  }
  if (!(s.slew_rate > 0)) fail("slew_rate must be > 0");
  if (!(s.torque_limit > 0)) fail("torque_limit must be > 0");
  if (!(s.velocity_limit > 0)) fail("velocity_limit must be > 0");
}

CommandLimits::CommandLimits(const CommandLimitSettings& settings) : settings_(settings) {
  CheckCommandLimitSettings(settings);
}

void CommandLimits::LimitTarget(double time, const JointArray& measured, JointTarget* target) {
  const CommandLimitSettings& s = settings_;
  const double dt = has_time_ ? time - time_ : 0;
  const JointArray& from = has_target_ ? target_ : measured;
  bool range = false, slew = false, velocity = false;
  for (int j = 0; j < kArmJoints; ++j) {
    double& p = target->position[j];
    p = Within(p, s.position_low[j] + s.range_margin, s.position_high[j] - s.range_margin, &range);
    if (has_time_ && dt >= 0) {
      const double step = s.slew_rate * dt;
      p = Within(p, from[j] - step, from[j] + step, &slew);
    }
    target->velocity[j] = Within(target->velocity[j], -s.velocity_limit, s.velocity_limit, &velocity);
  }
  counts_.range += range;
  counts_.slew += slew;
  counts_.velocity_target += velocity;
  has_time_ = true;
  time_ = time;
  has_target_ = true;
  target_ = target->position;
}

void CommandLimits::NoTarget(double time) {
  has_time_ = true;
  time_ = time;
  has_target_ = false;
}

void CommandLimits::LimitCommand(const JointArray& velocity, MotorCommand* command) {
  const CommandLimitSettings& s = settings_;
  bool cut = false, onset = false, saturated = false;
  for (int j = 0; j < kArmJoints; ++j) {
    double& tau = command->torque[j];
    const double excess = std::abs(velocity[j]) - s.velocity_limit;
    if (excess > 0) {
      const double direction = velocity[j] > 0 ? 1.0 : -1.0;
      if (tau * direction > 0) tau = 0;
      tau -= direction * s.velocity_damping[j] * excess;
      onset |= !cut_[j];
      cut = true;
    }
    cut_[j] = excess > 0;
    tau = Within(tau, -s.torque_limit, s.torque_limit, &saturated);
  }
  counts_.velocity_cut += cut;
  counts_.velocity_cut_onsets += onset;
  counts_.saturated += saturated;
}

}  // namespace dexmpc
