/// \file
/// The Robot a driver process drives when the arms are simulated: the world process plays the
/// Phantom devices, sending their encoder samples and taking motor commands over the network, so
/// the driver runs the same code on it as on the real arms' driver.
#pragma once

#include <span>
#include <vector>

#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/net/receive_filter.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

class DeviceRobot : public Robot {
 public:
  /// arms: the platform's arm of each of this robot's arms. Commands go to world_peer on sink;
  /// sender_id is the driver's peer number (by rules.peers, whose checks its receiver applies).
  DeviceRobot(std::vector<int> arms, net::DatagramSink* sink, int world_peer, uint16_t sender_id, uint16_t session = 1,
              double sample_period = 0.001, const net::ReceiveRules& rules = {});

  /// A datagram from the world process (encoder samples) that came from peer `source`, received
  /// at `now` (s).
  void Receive(std::span<const uint8_t> datagram, int source, double now);

  int num_arms() const override { return static_cast<int>(arms_.size()); }
  double time() const override { return time_; }  ///< the newest sample's
  double sample_period() const override { return sample_period_; }
  bool ReadEncoders(int arm, EncoderSample* out) override;
  /// As the world's devices reported them with the newest sample.
  bool ReadAppliedTorques(int arm, JointArray* out) override;
  bool ZeroEncoders(int, const JointArray&) override { return false; }  ///< the world's jig
  void SendCommand(int arm, const MotorCommand& command) override;

  const net::ReceiveCounters& counters() const { return filter_.counters(); }

 private:
  std::vector<int> arms_;
  net::DatagramSink* sink_;
  int world_peer_;
  double sample_period_;
  double time_ = 0;
  std::vector<bool> has_sample_;
  std::vector<EncoderSample> samples_;
  std::vector<JointArray> applied_;
  net::ReceiveFilter filter_;
  net::Header header_;
  net::Payload payload_;
  net::MessageSender sender_;
};

}  // namespace dexmpc
