#include "dexmpc/processes/world_process.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "dexmpc/core/error.h"
#include "dexmpc/distributed/hub_node.h"
#include "dexmpc/experiments/world_access.h"
#include "dexmpc/net/message_sender.h"
#include "dexmpc/processes/loop_stats.h"
#include "dexmpc/processes/process_clock.h"
#include "dexmpc/processes/process_report.h"
#include "dexmpc/processes/udp_link.h"
#include "dexmpc/world/world_node.h"
#include "dexmpc/core/time_slack.h"

namespace dexmpc {

bool ApplyWorldCommand(const net::WorldCommand& c, SimulationAccess* access, const mjModel* m, int num_arms) {
  for (const double v : c.values) {
    if (!std::isfinite(v)) return false;
  }
  switch (c.code) {
    case net::WorldCommandCode::kSetTarget: access->SetTarget(c.values.data(), c.values.data() + 3); return true;
    case net::WorldCommandCode::kMoveBase:
      if (c.index < 0 || c.index >= num_arms) return false;
      access->MoveBase(c.index, c.values.data(), c.values.data() + 3);
      return true;
    case net::WorldCommandCode::kApplyForce:
      if (c.index < 0 || c.index >= m->nbody) return false;
      access->ApplyForce(c.index, c.values.data());
      return true;
    case net::WorldCommandCode::kStart: return true;
  }
  return false;
}

int RunWorldProcess(const WorldProcessSettings& s, StopSignal* stop) {
  const ProcessConfig& c = s.config;
  const net::PeerMap peers = c.peer_map();
  SimulatedWorld world(s.world_path, s.variation, s.sphere_cylinder);
  CheckArms(c, world.num_arms());
  SimulatedPhantom phantom(&world, s.phantom);
  SimulatedMocap mocap(world.model(), world.data(), s.mocap);
  const mjModel* m = world.model();
  if (m->nq > net::kMaxStateSize || m->nv > net::kMaxStateSize || m->nmocap > net::kMaxMocapBodies) {
    throw InputError(s.world_path, "", "the world's state does not fit a WorldState datagram");
  }
  const uint16_t session = NewSession();
  WorldNodeSettings ns;
  ns.drivers = c.robotd_arms;
  ns.driver_peers.clear();
  for (int d = 0; d < c.num_drivers(); ++d) ns.driver_peers.push_back(peers.driver(d));
  ns.mocap_peer = peers.mocap();
  ns.sender_id = static_cast<uint16_t>(peers.world());
  ns.session = session;
  ns.rules = c.receive_rules();
  WorldNode node(&world, &phantom, &mocap, ns);
  SimulatedWorldAccess access(&world);
  // the world's links stand for the wires to the arms and the cameras: no faults
  UdpLink link(c.world, c.peers());
  net::ReceiveFilter script_filter(ns.sender_id, ns.rules);
  net::MessageSender truth_sender(ns.sender_id, session, ns.rules.key);
  net::WorldState truth;
  net::Header header;
  net::Payload payload;
  std::vector<uint8_t> buffer(net::kMaxDatagramSize);
  LoopStats loop;
  uint64_t events = 0, refused_commands = 0;
  // nothing diverges: the world's fastest joint and whether its state stayed finite
  double max_speed = 0;
  bool finite = true;

  const double period = phantom.sample_period();
  const int steps = static_cast<int>(std::lround(period / world.timestep()));
  node.StandStill(true);
  mocap.Capture(world.time());
  std::printf("world: %s on %s, %d arms, standing still until the experiment starts\n", s.world_path.c_str(),
              c.world.ToString().c_str(), world.num_arms());
  std::fflush(stdout);
  const double start = MonotonicNow();
  while (!stop->requested() && world.time() < s.duration - kTimeSlack) {
    // the world's time on the wall clock: the next period starts when it is due
    SleepUntil(start + world.time());
    loop.Tick(MonotonicNow());
    int source = net::kUnknownSource;
    for (size_t n; (n = link.Receive(MonotonicNow(), buffer, &source)) > 0;) {
      const std::span<const uint8_t> datagram = std::span(buffer).first(n);
      net::MessageType type;
      if (net::PeekType(datagram, &type) && type == net::MessageType::kWorldCommand) {
        if (!script_filter.Accept(datagram, source, world.time(), &header, &payload)) continue;
        const auto& command = std::get<net::WorldCommand>(payload);
        if (node.standing_still()) {  // the script's first event, or its start
          std::printf("world: the experiment starts at %.3f s\n", world.time());
          std::fflush(stdout);
        }
        node.StandStill(false);
        if (ApplyWorldCommand(command, &access, m, world.num_arms())) {
          ++events;
        } else {
          ++refused_commands;
        }
      } else {
        node.Receive(datagram, source, world.time());
      }
    }
    for (int i = 0; i < steps; ++i) node.Advance(&link);
    node.SendEncoders(&link);
    for (int i = 0; i < m->nv; ++i) {
      finite &= std::isfinite(world.data()->qvel[i]);
      max_speed = std::fmax(max_speed, std::fabs(world.data()->qvel[i]));
    }
    const mjData* d = world.data();
    truth.state.time = d->time;
    truth.state.flags = 1;
    FillStateMessage(m, d->qpos, d->qvel, d->mocap_pos, d->mocap_quat, &truth.state);
    truth_sender.Send(&link, peers.control(), world.time(), truth);
  }
  const LoopFigures f = loop.Figures();
  WriteProcessReport(s.report, {{"process", "world"},
                                {"cpu_s", CpuSeconds()},
                                {"loop", LoopJson(f)},
                                {"world_time_s", world.time()},
                                {"lag_s", MonotonicNow() - start - world.time()},
                                {"steps", node.status().steps},
                                {"commands", node.status().commands},
                                {"events", events},
                                {"refused_commands", refused_commands},
                                {"frames", node.status().frames},
                                {"max_joint_speed", max_speed},
                                {"state_finite", finite},
                                {"receive", ReceiveJson(Sum(node.counters(), script_filter.counters()))},
                                {"link", LinkJson(link)}});
  std::printf("world: stopped at %.3f s (%.0f Hz, period p99 %.3f ms)\n", world.time(), f.rate_hz, f.p99_ms);
  return 0;
}

}  // namespace dexmpc
