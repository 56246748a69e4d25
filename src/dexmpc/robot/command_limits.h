/// \file
/// The driver's limits on one arm, between its PD controller and Robot::SendCommand: the safety
/// every Robot keeps (robot/robot.h), written once for the robot-rate loop (robot/arm_servo.h) that
/// both plants run.
///
/// On the target, before the PD (model joints, the plan's convention):
///   1. the position is clamped to [position_low + range_margin, position_high - range_margin];
///   2. it moves at most slew_rate * (t - t_prev) from the previous tick's limited target; after a
///      tick without a target (the arm damped) from the measured angles instead; the first tick
///      after construction, when no time step is known, only the range holds;
///   3. the velocity is clamped to +-velocity_limit.
///
/// On the command, after the PD (Phantom joints, the motors' convention):
///   4. the velocity cut: on a joint faster than velocity_limit, torque that would speed it up
///      further is dropped and velocity_damping times the excess speed is added against it (the
///      damping's onset, a joint crossing the limit, is counted);
///   5. saturation at +-torque_limit.
///
/// A value inside its limits passes bit for bit, so with limits that do not bind the loop runs as
/// without them. The defaults (docs/robot.md, "The driver's limits") are the Phantom Premium's
/// data: its mechanical ranges, the 0.14 N m motors through cables of ratio ~10, and the simulated
/// Phantom's velocity limit. Units SI; one thread; no allocation.
#pragma once

#include <cstdint>
#include <numbers>

#include "dexmpc/core/arm_joints.h"
#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

inline constexpr double kDegree = std::numbers::pi / 180;

struct CommandLimitSettings {
  /// The Premium's ranges as model joints (rad): yaw +-90 deg, thigh -124 .. 119 deg, and the shin
  /// relative to the thigh 35 .. 155 deg (the linkage's q2 - q3 <= 65 deg and q3 - q2 <= 55 deg).
  JointArray position_low = {-90 * kDegree, -124 * kDegree, 35 * kDegree};
  JointArray position_high = {90 * kDegree, 119 * kDegree, 155 * kDegree};
  double range_margin = 0.05;  ///< rad kept inside each end of a range
  double slew_rate = 20;       ///< rad/s: the most a target position moves per second
  double torque_limit = 1.4;   ///< N m at each Phantom joint: 0.14 N m motors x cable ratio ~10
  double velocity_limit = 10;  ///< rad/s: faster targets are clamped, faster joints cut
  JointArray velocity_damping = {0.4, 0.4, 0.08};  ///< N m s/rad on the speed beyond the limit
};

/// Throws std::invalid_argument naming the setting for a range whose low end (with the margin) is
/// not below its high end, or a limit that is not positive (the damping not negative).
void CheckCommandLimitSettings(const CommandLimitSettings& settings);

/// Ticks on which a limit changed something (any joint), since construction.
struct CommandLimitCounts {
  uint64_t range = 0;      ///< a target position outside its range, clamped
  uint64_t slew = 0;       ///< a target position moving faster than slew_rate, held back
  uint64_t velocity_target = 0;  ///< a target velocity beyond velocity_limit, clamped
  uint64_t velocity_cut = 0;     ///< a joint over velocity_limit: its torque cut, damping added
  uint64_t velocity_cut_onsets = 0;  ///< a joint crossing velocity_limit: the cut's damping begins
  uint64_t saturated = 0;  ///< a torque beyond torque_limit, saturated
  bool any() const { return range || slew || velocity_target || velocity_cut || saturated; }
};

class CommandLimits {
 public:
  /// Throws as CheckCommandLimitSettings.
  explicit CommandLimits(const CommandLimitSettings& settings = {});

  /// Steps 1-3 on the target of the tick at robot time `time`; `measured`: the arm's decoded
  /// angles (model joints, rad).
  void LimitTarget(double time, const JointArray& measured, JointTarget* target);
  /// The tick at `time` had no target (the arm was damped): the next target slews from the
  /// measured angles.
  void NoTarget(double time);
  /// Steps 4-5 on a command; `velocity`: the arm's decoded Phantom joint velocities (rad/s).
  void LimitCommand(const JointArray& velocity, MotorCommand* command);

  const CommandLimitCounts& counts() const { return counts_; }
  const CommandLimitSettings& settings() const { return settings_; }

 private:
  CommandLimitSettings settings_;
  CommandLimitCounts counts_;
  bool has_time_ = false;     // a tick was seen: its time is time_
  double time_ = 0;
  bool has_target_ = false;   // the last tick had a target: target_
  JointArray target_{};
  std::array<bool, kArmJoints> cut_{};  // the joint was over velocity_limit on the last command
};

}  // namespace dexmpc
