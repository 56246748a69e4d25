/// \file
/// The robot driver process's loop (`dexmpc robotd`), without its sockets: up to two arms'
/// robot-rate loops (robot/arm_servo.h, the same as the in-process plant's) on the newest setpoints
/// from the control process, and the encoder stream to the hub.
///
/// Per tick (Tick, at the robot's rate):
///   1. each arm's newest encoder sample from the robot (its Robot: the Phantom driver, or the
///      simulated world's device link);
///   2. its servo's command for it: the newest setpoints accepted for it (net::PolicySetpoints, a
///      plan sent again only keeping them fresh) with a new plan blended in, or, when none arrived
///      within the servo's setpoint_timeout (robot clock), the arm damped to rest (counted);
///   3. the command is sent to the robot, which adds its own safety (saturation, velocity and
///      joint limits, its watchdog);
///   4. one encoder-samples datagram with the tick's samples and the torques the robot applied
///      over the period before them (Robot::ReadAppliedTorques; zero when it does not report
///      them), to the hub.
///
/// Datagrams from the network go through a ReceiveFilter (Receive): setpoints only from the
/// control, and from one control session at a time. The session whose setpoints were accepted
/// owns the arms while it is heard; another one's are refused, and answered with a
/// SessionRefused datagram, until the owner's setpoints have been silent longer than the servo's
/// setpoint_timeout (the watchdog: the arms are being damped by then). One thread; no allocation
/// after construction.
#pragma once

#include <span>
#include <vector>

#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/net/receive_filter.h"
#include "dexmpc/robot/arm_servo.h"
#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

struct DriverNodeSettings {
  /// the platform's arm of each of the robot's arms (robot arm i is platform arm arms[i])
  std::vector<int> arms = {0, 1};
  ArmServoSettings servo;                  ///< the robot-rate loop of every arm
  int hub_peer = 4;                        ///< where the encoder samples go (DatagramSink)
  uint16_t sender_id = 1;                  ///< in the datagrams it sends: its peer number
  uint16_t session = 1;
  /// the receive filter's (its session_timeout is the servo's setpoint_timeout) and the key
  net::ReceiveRules rules;
};

struct DriverNodeStatus {
  uint64_t ticks = 0;
  uint64_t damped_ticks = 0;     ///< arm-ticks without fresh setpoints
  uint64_t setpoints = 0;        ///< setpoint datagrams accepted
  uint64_t foreign_setpoints = 0;  ///< for an arm this driver does not drive
  uint64_t sessions_refused = 0;   ///< SessionRefused answers sent
};

class DriverNode {
 public:
  /// robot: its arms are the platform's settings.arms; pd: one per robot arm (their
  /// calibrations decode the encoders). Throws std::invalid_argument when the sizes differ, and
  /// as ArmServo for invalid settings.
  DriverNode(Robot* robot, std::vector<PdSettings> pd, const DriverNodeSettings& settings = {});

  /// A datagram from the network that came from peer `source` (net::kUnknownSource: from an
  /// address that is no peer's), received at robot time `now`; a refused control session is
  /// answered on sink.
  void Receive(std::span<const uint8_t> datagram, int source, double now, net::DatagramSink* sink);

  /// One robot tick; sends the encoder datagram to the hub (none when no arm had a sample).
  void Tick(net::DatagramSink* sink);

  /// Whether arm i of the robot is being damped (no fresh setpoints).
  bool damping(int i) const { return servos_.at(i).damping(); }
  const ArmServo& servo(int i) const { return servos_.at(i); }
  const DriverNodeStatus& status() const { return status_; }
  const net::ReceiveCounters& counters() const { return filter_.counters(); }

 private:
  Robot* robot_;
  DriverNodeSettings settings_;
  std::vector<ArmServo> servos_;
  ArmPlan plan_;  // scratch: a setpoints message's plan
  net::ReceiveFilter filter_;
  net::Header header_;
  net::Payload payload_;
  net::EncoderSamples samples_;
  net::MessageSender sender_;
  DriverNodeStatus status_;
};

}  // namespace dexmpc
