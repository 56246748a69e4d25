/// \file
/// The simulation access (experiments/simulation_access.h) of a control process whose world is the
/// world process: scripted events go to it as net::WorldCommand datagrams, and its true state comes
/// back as net::WorldState at 1 kHz into a mirror of the world (the same model, variations and
/// mounted fingertips, built from the same settings), from which the truth is read for logs and
/// figures. The mirror never steps: it only shows the world's newest state.
#pragma once

#include <span>
#include <string>

#include "dexmpc/experiments/world_access.h"
#include "dexmpc/net/datagram_sink.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/net/receive_filter.h"
#include "dexmpc/world/simulated_phantom.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {

struct RemoteWorldSettings {
  std::string world_path;
  WorldVariation variation;
  SimulatedPhantomSettings phantom;  ///< its hidden errors mount the mirror's fingertips
  int world_peer = 0;
  uint16_t sender_id = 0, session = 1;  ///< sender_id: the control's peer number
  net::ReceiveRules rules;
};

class RemoteWorld : public SimulationAccess {
 public:
  /// Commands go to settings.world_peer on sink (which must outlive this).
  RemoteWorld(const RemoteWorldSettings& settings, net::DatagramSink* sink);

  /// A datagram from the world process (its state) that came from peer `source`, received at
  /// `now` (platform clock).
  void Receive(std::span<const uint8_t> datagram, int source, double now);
  bool has_state() const { return states_ > 0; }
  uint64_t states() const { return states_; }
  const net::ReceiveCounters& counters() const { return filter_.counters(); }

  /// The experiment begins: the world stops standing still.
  void Start(double now);

  void SetTarget(const double pos[3], const double quat[4]) override;
  WorldTruth Truth() const override { return access_.Truth(); }
  void MoveBase(int arm, const double pos[3], const double quat[4]) override;
  void ApplyForce(int body, const double force[3]) override;
  /// Throws InputError: the world process takes its variation when it starts, none over the network.
  void VaryWorld(const WorldVariation& variation) override;
  const mjModel* world_model() const override { return mirror_.model(); }
  const Platform& world_platform() const override { return mirror_.platform(); }
  const mjData* world_data() const override { return mirror_.data(); }
  /// The mirror's state: changing it changes nothing in the world.
  mjData* mutable_world_data() override { return mirror_.mutable_data(); }

 private:
  void Send(net::WorldCommandCode code, int index, std::span<const double> values);

  SimulatedWorld mirror_;
  SimulatedPhantom phantom_;  // mounts the fingertips as the world's driver did
  SimulatedWorldAccess access_;
  RemoteWorldSettings settings_;
  net::DatagramSink* sink_;
  net::ReceiveFilter filter_;
  net::Header header_;
  net::Payload payload_;
  net::MessageSender sender_;
  double now_ = 0;
  uint64_t states_ = 0;
};

}  // namespace dexmpc
