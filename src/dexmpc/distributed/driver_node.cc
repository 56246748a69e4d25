#include "dexmpc/distributed/driver_node.h"

#include <stdexcept>

#include "dexmpc/distributed/arm_setpoints.h"

namespace dexmpc {
namespace {

// A control session owns the arms until its setpoints have been silent for the watchdog's time.
net::ReceiveRules WatchdogRules(const DriverNodeSettings& s) {
  net::ReceiveRules rules = s.rules;
  rules.session_timeout = s.servo.setpoint_timeout;
  return rules;
}

}  // namespace

DriverNode::DriverNode(Robot* robot, std::vector<PdSettings> pd, const DriverNodeSettings& settings)
    : robot_(robot), settings_(settings), plan_(MakeArmPlanStorage(net::kMaxPolicyKnots)),
      filter_(settings.sender_id, WatchdogRules(settings)), sender_(settings.sender_id, settings.session, settings.rules.key) {
  if (static_cast<int>(pd.size()) != robot->num_arms() || static_cast<int>(settings.arms.size()) != robot->num_arms() ||
      robot->num_arms() > net::kMaxArmsPerMessage) {
    throw std::invalid_argument("DriverNode: one PdSettings and one platform arm per robot arm (at most 8)");
  }
  servos_.reserve(pd.size());
  for (const PdSettings& s : pd) servos_.emplace_back(s, settings.servo, net::kMaxPolicyKnots);
}

void DriverNode::Receive(std::span<const uint8_t> datagram, int source, double now, net::DatagramSink* sink) {
  if (!filter_.Accept(datagram, source, now, &header_, &payload_)) {
    net::SessionRefused refused;
    double last = 0;
    if (filter_.refusal() == net::Refusal::kInUse && filter_.Owner(header_.sender, &refused.owner_session, &last)) {
      refused.refused_session = header_.session;
      refused.owner_silent = now - last;
      status_.sessions_refused += sender_.Send(sink, header_.sender, now, refused);
    }
    return;
  }
  const auto* setpoints = std::get_if<net::PolicySetpoints>(&payload_);
  if (!setpoints) return;
  for (size_t i = 0; i < servos_.size(); ++i) {
    if (settings_.arms[i] != setpoints->arm) continue;
    if (FromSetpoints(*setpoints, &plan_) && servos_[i].SetPlan(plan_, now)) ++status_.setpoints;
    return;
  }
  ++status_.foreign_setpoints;
}

void DriverNode::Tick(net::DatagramSink* sink) {
  ++status_.ticks;
  samples_.count = 0;
  for (size_t i = 0; i < servos_.size(); ++i) {
    const int arm = static_cast<int>(i);
    ArmServo& servo = servos_[i];
    EncoderSample sample;
    if (!robot_->ReadEncoders(arm, &sample)) continue;
    const uint64_t damped = servo.damped_ticks();
    robot_->SendCommand(arm, servo.Update(sample));
    status_.damped_ticks += servo.damped_ticks() - damped;
    net::ArmEncoderSample& s = samples_.arms[samples_.count++];
    s.arm = static_cast<uint16_t>(settings_.arms[i]);
    s.counts = sample.counts;
    s.time = sample.time;
    s.torque = {};
    robot_->ReadAppliedTorques(arm, &s.torque);
  }
  if (samples_.count > 0) sender_.Send(sink, settings_.hub_peer, robot_->time(), samples_);
}

}  // namespace dexmpc
