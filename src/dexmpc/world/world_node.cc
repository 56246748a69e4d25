#include "dexmpc/world/world_node.h"

#include <stdexcept>

namespace dexmpc {

WorldNode::WorldNode(SimulatedWorld* world, SimulatedPhantom* phantom, SimulatedMocap* mocap,
                     const WorldNodeSettings& settings)
    : world_(world), phantom_(phantom), mocap_(mocap), settings_(settings), filter_(settings.sender_id, settings.rules),
      sender_(settings.sender_id, settings.session, settings.rules.key) {
  if (settings.drivers.size() != settings.driver_peers.size()) {
    throw std::invalid_argument("WorldNodeSettings: one peer per driver");
  }
  for (const std::vector<int>& arms : settings.drivers) {
    if (static_cast<int>(arms.size()) > net::kMaxArmsPerMessage) throw std::invalid_argument("WorldNodeSettings: too many arms");
    for (int arm : arms) {
      if (arm < 0 || arm >= world->num_arms()) throw std::invalid_argument("WorldNodeSettings: no arm " + std::to_string(arm));
    }
  }
  frame_.Reserve(mocap->max_points());
}

void WorldNode::Receive(std::span<const uint8_t> datagram, int source, double now) {
  if (!filter_.Accept(datagram, source, now, &header_, &payload_)) return;
  const auto* command = std::get_if<net::MotorCommand>(&payload_);
  if (!command || command->arm >= phantom_->num_arms()) return;
  phantom_->SendCommand(command->arm, MotorCommand{command->time, command->torque});
  ++status_.commands;
}

void WorldNode::SendEncoders(net::DatagramSink* sink) {
  phantom_->Sense();
  EncoderSample sample;
  if (phantom_->ReadEncoders(0, &sample) && sample.time != last_sample_time_) {
    last_sample_time_ = sample.time;
    for (size_t d = 0; d < settings_.drivers.size(); ++d) {
      samples_.count = 0;
      for (int arm : settings_.drivers[d]) {
        JointArray applied{};
        if (!phantom_->ReadEncoders(arm, &sample) || !phantom_->ReadAppliedTorques(arm, &applied)) continue;
        samples_.arms[samples_.count++] = {static_cast<uint16_t>(arm), sample.counts, sample.time, applied};
      }
      sender_.Send(sink, settings_.driver_peers[d], world_->time(), samples_);
    }
  }
}

void WorldNode::Advance(net::DatagramSink* sink) {
  if (still_) {
    world_->StandStill();
  } else {
    phantom_->Actuate();
    world_->Step();
  }
  ++status_.steps;
  mocap_->Capture(world_->time());
  while (mocap_->Poll(world_->time(), &frame_)) {
    points_.capture_time = frame_.capture_time;
    points_.frame_number = static_cast<uint32_t>(frame_.frame_number);
    points_.count = std::min(frame_.num_points(), net::kMaxMocapPoints);
    status_.truncated_frames += frame_.num_points() > net::kMaxMocapPoints;
    for (int i = 0; i < points_.count; ++i) {
      for (int k = 0; k < 3; ++k) points_.points[i][k] = frame_.points[i][k];
    }
    status_.frames += sender_.Send(sink, settings_.mocap_peer, world_->time(), points_);
  }
}

}  // namespace dexmpc
