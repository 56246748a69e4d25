#include "dexmpc/distributed/device_robot.h"

#include <algorithm>

namespace dexmpc {

DeviceRobot::DeviceRobot(std::vector<int> arms, net::DatagramSink* sink, int world_peer, uint16_t sender_id,
                         uint16_t session, double sample_period, const net::ReceiveRules& rules)
    : arms_(std::move(arms)), sink_(sink), world_peer_(world_peer), sample_period_(sample_period),
      has_sample_(arms_.size(), false), samples_(arms_.size()), applied_(arms_.size()), filter_(sender_id, rules),
      sender_(sender_id, session, rules.key) {}

void DeviceRobot::Receive(std::span<const uint8_t> datagram, int source, double now) {
  if (!filter_.Accept(datagram, source, now, &header_, &payload_)) return;
  const auto* samples = std::get_if<net::EncoderSamples>(&payload_);
  if (!samples) return;
  for (int k = 0; k < samples->count; ++k) {
    const net::ArmEncoderSample& s = samples->arms[k];
    const auto it = std::find(arms_.begin(), arms_.end(), s.arm);
    if (it == arms_.end()) continue;
    const size_t i = static_cast<size_t>(it - arms_.begin());
    samples_[i] = {s.time, s.counts};
    applied_[i] = s.torque;
    has_sample_[i] = true;
    time_ = std::max(time_, s.time);
  }
}

bool DeviceRobot::ReadEncoders(int arm, EncoderSample* out) {
  if (!has_sample_.at(arm)) return false;
  *out = samples_[arm];
  return true;
}

bool DeviceRobot::ReadAppliedTorques(int arm, JointArray* out) {
  if (!has_sample_.at(arm)) return false;
  *out = applied_[arm];
  return true;
}

void DeviceRobot::SendCommand(int arm, const MotorCommand& command) {
  net::MotorCommand message;
  message.arm = static_cast<uint16_t>(arms_.at(arm));
  message.time = command.time;
  message.torque = command.torque;
  sender_.Send(sink_, world_peer_, time_, message);
}

}  // namespace dexmpc
