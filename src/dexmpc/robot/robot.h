/// \file
/// The driver interface of the Phantom platform: what a real driver implements and what the
/// simulated one (world/simulated_phantom.h) implements for the world model.
///
/// Everything here is in the Phantom convention (joints p = yaw, thigh, shin against the base; see
/// phantom_kinematics.h), in the units of the hardware: raw encoder counts in, motor-side joint
/// torques out. Times are on the robot's clock, Robot::time(), in seconds. The calls are made from
/// one thread (the robot-rate control loop) and must not allocate.
///
/// The safety every Robot keeps, whoever commands it. The commands a Robot is sent come from the
/// robot-rate loop (arm_servo.h), whose limits (command_limits.h: the targets inside the joints'
/// ranges with a margin and slewed, the joints' speed cut, the torques saturated) are the
/// controller's side. A driver must keep its own besides, as the device's firmware would, because
/// a command can come from anything that calls SendCommand:
///   - saturation: no motor torque beyond the motors' limit (N m at the joint);
///   - a velocity cut: on a joint faster than its limit, no torque that speeds it up further, and
///     damping on the excess speed;
///   - the joint ranges: near an end, torque towards it scaled down, and a spring and a damper
///     pushing back;
///   - the watchdog: a command older than its timeout is ignored and the arm damped to rest.
///
/// ReadAppliedTorques reports what the driver applied after all of them. The simulated Phantom
/// (world/simulated_phantom.h) keeps these; docs/robot.md has both layers' values.
#pragma once

#include "dexmpc/core/arm_joints.h"

namespace dexmpc {

/// One reading of an arm's three encoders.
struct EncoderSample {
  double time = 0;      ///< when the encoders were latched, robot clock (s)
  CountArray counts{};  ///< raw quadrature counts, Phantom joint order and sign
};

/// Torques for an arm's three motors, expressed at the joints.
struct MotorCommand {
  double time = 0;       ///< the robot time the command was computed for (normally the time of the
                         ///< encoder sample it was computed from); the watchdog ages it
  JointArray torque{};   ///< N m at each Phantom joint (motor torque x cable ratio), Phantom signs
};

class Robot {
 public:
  virtual ~Robot() = default;

  /// Number of arms; arms are 0 .. num_arms() - 1.
  virtual int num_arms() const = 0;

  /// The robot's clock (s), monotonic.
  virtual double time() const = 0;

  /// The period at which the encoders are sampled (s), nominally 0.001.
  virtual double sample_period() const = 0;

  /// Copies the newest encoder sample of an arm into *out. False (and *out unchanged) when the
  /// arm has no sample yet or its device failed. Reading twice may return the same sample: compare
  /// the times.
  virtual bool ReadEncoders(int arm, EncoderSample* out) = 0;

  /// Copies into *out the torques the arm's motors applied over the sample period before the newest
  /// encoder sample (N m at the Phantom joints, Phantom signs): the command after the driver's
  /// saturation and safety terms, or its damping. False (and *out unchanged) when the arm has no
  /// sample yet or its device does not report them.
  virtual bool ReadAppliedTorques(int arm, JointArray* out) = 0;

  /// The arm is held at `angles` (Phantom joints, rad), by hand on its jig: the driver resets the
  /// arm's encoder counters so that the nominal calibration reads `angles` there from the next
  /// sample on (as the Phantom's own reset does). False when it cannot. A kinematic calibration
  /// holds until the encoders are zeroed again.
  virtual bool ZeroEncoders(int arm, const JointArray& angles) = 0;

  /// Replaces the arm's command. The driver applies the newest command until a newer one arrives;
  /// when the newest is older than the driver's watchdog timeout it ignores it and damps the arm to
  /// rest. Commands with a non-finite torque are rejected (the previous one stays in force).
  virtual void SendCommand(int arm, const MotorCommand& command) = 0;
};

}  // namespace dexmpc
