// The robot driver process's loop (`dexmpc robotd`), without its sockets: up to two arms' PD
// position loops at the robot rate on the newest setpoints from the control process, the safety
// the network needs, and the encoder stream to the hub.
//
// Per tick (Tick, at the robot's rate):
//   1. each arm's newest encoder sample from the robot (its Robot: the Phantom driver, or the
//      simulated world's device link);
//   2. its target: the newest setpoints accepted for it (net::PolicySetpoints) evaluated at the
//      sample's time, a new plan's blended in (plan_switch_blend.h), when they arrived within
//      setpoint_timeout (robot clock); otherwise the arm is damped to rest,
//      tau = -damping * (Phantom joint velocity), and counted;
//   3. the PD command (pd_controller.h) is sent to the robot, which adds its own safety
//      (saturation, velocity and joint limits, its watchdog);
//   4. one encoder-samples datagram with the tick's samples, to the hub.
// Datagrams from the network go through a ReceiveFilter (Receive). No allocation after
// construction.
#pragma once

#include <span>
#include <vector>

#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/net/receive_filter.h"
#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/robot/plan_switch_blend.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

struct DriverNodeSettings {
  // the platform's arm of each of the robot's arms (robot arm i is platform arm arms[i])
  std::vector<int> arms = {0, 1};
  double setpoint_timeout = 0.05;          // s, robot clock
  JointArray damping = {1.0, 1.0, 0.1};    // N m s/rad at the Phantom joints, when damping
  int hub_peer = 0;                        // where the encoder samples go (DatagramSink)
  uint16_t sender_id = 1;                  // in the datagrams it sends
  uint16_t session = 1;
  double max_age = 0.1;                    // the receive filter's (s)
  double plan_blend = kDefaultPlanBlend;   // plan switches blended (robot/plan_switch_blend.h)
};

struct DriverNodeStatus {
  uint64_t ticks = 0;
  uint64_t damped_ticks = 0;     // arm-ticks without fresh setpoints
  uint64_t setpoints = 0;        // setpoint datagrams accepted
  uint64_t foreign_setpoints = 0;  // for an arm this driver does not drive
};

class DriverNode {
 public:
  // robot: its arms are the platform's settings.arms; pd: one per robot arm (their
  // calibrations decode the encoders). Throws std::invalid_argument when the sizes differ.
  DriverNode(Robot* robot, std::vector<PdSettings> pd, const DriverNodeSettings& settings = {});

  // A datagram from the network, received at robot time `now`.
  void Receive(std::span<const uint8_t> datagram, double now);

  // One robot tick; sends the encoder datagram to the hub (none when no arm had a sample).
  void Tick(net::DatagramSink* sink);

  // Whether arm i of the robot is being damped (no fresh setpoints).
  bool damping(int i) const { return arms_.at(i).damping; }
  const DriverNodeStatus& status() const { return status_; }
  const net::ReceiveCounters& counters() const { return filter_.counters(); }

 private:
  struct Arm {
    Arm(const PdSettings& pd_settings, double plan_blend) : pd(pd_settings), blend(plan_blend) {}
    PdController pd;
    bool has_setpoints = false;
    double received = 0;  // robot time the newest setpoints were accepted
    net::PolicySetpoints setpoints;
    bool damping = true;
    bool new_plan = false;    // setpoints of a plan not yet in force (a resent one is not new)
    JointTarget plan_target;  // the plan's own last target, before blending
    PlanSwitchBlend blend;
  };
  Robot* robot_;
  DriverNodeSettings settings_;
  std::vector<Arm> arms_;
  net::ReceiveFilter filter_;
  net::Header header_;
  net::Payload payload_;
  net::EncoderSamples samples_;
  net::MessageSender sender_;
  DriverNodeStatus status_;
};

}  // namespace dexmpc
