/// \file
/// The simulated world's process loop (`dexmpc world`), without its sockets: it stands in for the
/// Phantom devices and the cameras. Each world step it latches the encoders and sends each
/// driver its arms' samples (with the torques their motors applied over the step before), takes the drivers' motor commands, steps the world, and sends the
/// motion capture's frames to the mocap process. On real hardware this process does not exist:
/// the drivers talk to their arms and the tracker is the cameras'.
#pragma once

#include <span>
#include <vector>

#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/net/receive_filter.h"
#include "dexmpc/world/simulated_mocap.h"
#include "dexmpc/world/simulated_phantom.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {

struct WorldNodeSettings {
  std::vector<std::vector<int>> drivers = {{0, 1}, {2, 3}};  ///< the arms of each driver
  std::vector<int> driver_peers = {1, 2};                    ///< where each driver's samples go
  int mocap_peer = 3;                                        ///< where the frames go
  uint16_t sender_id = 0, session = 1;  ///< sender_id: its peer number
  net::ReceiveRules rules;  ///< the receive filter's (motor commands only from the arms' drivers), and the key
};

struct WorldNodeStatus {
  uint64_t steps = 0, commands = 0, frames = 0;
  uint64_t truncated_frames = 0;  ///< frames with more points than a datagram holds
};

class WorldNode {
 public:
  /// All three must outlive the node. Throws std::invalid_argument for a driver list and peer
  /// list of different sizes, or an arm the world does not have.
  WorldNode(SimulatedWorld* world, SimulatedPhantom* phantom, SimulatedMocap* mocap, const WorldNodeSettings& settings);

  /// A datagram from a driver (motor commands for its own arms) that came from peer `source`,
  /// received at world time `now`.
  void Receive(std::span<const uint8_t> datagram, int source, double now);

  /// One world step: SendEncoders, then Advance.
  void Step(net::DatagramSink* sink) {
    SendEncoders(sink);
    Advance(sink);
  }
  /// Latches the encoders and, when a new sample is due, sends each driver its arms' samples.
  void SendEncoders(net::DatagramSink* sink);
  /// The newest commands to the motors, the world step, the frames to the mocap process.
  void Advance(net::DatagramSink* sink);

  /// While standing still the world's time goes on, its sensors report, and nothing moves (the
  /// commands are taken and not applied): the world process waits so for its experiment to begin.
  void StandStill(bool still) { still_ = still; }
  bool standing_still() const { return still_; }

  const WorldNodeStatus& status() const { return status_; }
  const net::ReceiveCounters& counters() const { return filter_.counters(); }

 private:
  SimulatedWorld* world_;
  SimulatedPhantom* phantom_;
  SimulatedMocap* mocap_;
  WorldNodeSettings settings_;
  net::ReceiveFilter filter_;
  net::Header header_;
  net::Payload payload_;
  net::EncoderSamples samples_;
  net::MocapPoints points_;
  MocapFrame frame_;
  net::MessageSender sender_;
  double last_sample_time_ = -1;
  bool still_ = false;
  WorldNodeStatus status_;
};

}  // namespace dexmpc
