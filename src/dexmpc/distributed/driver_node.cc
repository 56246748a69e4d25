#include "dexmpc/distributed/driver_node.h"

#include <stdexcept>

#include "dexmpc/distributed/arm_setpoints.h"

namespace dexmpc {

DriverNode::DriverNode(Robot* robot, std::vector<PdSettings> pd, const DriverNodeSettings& settings)
    : robot_(robot), settings_(settings), filter_(settings.max_age), sender_(settings.sender_id, settings.session) {
  if (static_cast<int>(pd.size()) != robot->num_arms() || static_cast<int>(settings.arms.size()) != robot->num_arms() ||
      robot->num_arms() > net::kMaxArmsPerMessage) {
    throw std::invalid_argument("DriverNode: one PdSettings and one platform arm per robot arm (at most 8)");
  }
  for (const PdSettings& s : pd) arms_.emplace_back(s, settings.plan_blend);
}

void DriverNode::Receive(std::span<const uint8_t> datagram, double now) {
  if (!filter_.Accept(datagram, now, &header_, &payload_)) return;
  const auto* setpoints = std::get_if<net::PolicySetpoints>(&payload_);
  if (!setpoints) return;
  for (size_t i = 0; i < arms_.size(); ++i) {
    if (settings_.arms[i] != setpoints->arm) continue;
    Arm& arm = arms_[i];
    arm.new_plan = arm.new_plan || !arm.has_setpoints || setpoints->start_time != arm.setpoints.start_time;
    arm.setpoints = *setpoints;
    arm.has_setpoints = true;
    arm.received = now;
    ++status_.setpoints;
    return;
  }
  ++status_.foreign_setpoints;
}

void DriverNode::Tick(net::DatagramSink* sink) {
  ++status_.ticks;
  samples_.count = 0;
  for (size_t i = 0; i < arms_.size(); ++i) {
    Arm& arm = arms_[i];
    EncoderSample sample;
    if (!robot_->ReadEncoders(static_cast<int>(i), &sample)) continue;
    arm.damping = !arm.has_setpoints || sample.time - arm.received > settings_.setpoint_timeout;
    MotorCommand command;
    if (!arm.damping) {
      const JointTarget target = SetpointAt(arm.setpoints, sample.time);
      if (arm.new_plan) arm.blend.Switch(sample.time, arm.plan_target, target);
      arm.new_plan = false;
      arm.plan_target = target;
      command = arm.pd.Update(sample, arm.blend.Apply(sample.time, target));
    } else {
      arm.pd.Update(sample, JointTarget{});  // keeps the velocity estimate current
      arm.blend.Reset();  // the next plan replaces no plan: nothing to blend from
      command.time = sample.time;
      for (int j = 0; j < kArmJoints; ++j) command.torque[j] = -settings_.damping[j] * arm.pd.velocities()[j];
      ++status_.damped_ticks;
    }
    robot_->SendCommand(static_cast<int>(i), command);
    net::ArmEncoderSample& s = samples_.arms[samples_.count++];
    s.arm = static_cast<uint16_t>(settings_.arms[i]);
    s.counts = sample.counts;
    s.time = sample.time;
  }
  if (samples_.count > 0) sender_.Send(sink, settings_.hub_peer, robot_->time(), samples_);
}

}  // namespace dexmpc
