#include "dexmpc/experiments/distributed_plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dexmpc {
namespace {

constexpr double kMaxWaitForState = 1.0;  // s of world time

net::ReceiveRules Rules(const net::PeerMap& peers) {
  net::ReceiveRules rules;
  rules.peers = peers;
  return rules;
}

WorldNodeSettings WorldSettings(const net::ReceiveRules& rules) {
  const net::PeerMap& peers = rules.peers;
  WorldNodeSettings s;
  s.rules = rules;
  s.drivers.clear();
  s.driver_peers.clear();
  for (int d = 0; d < peers.num_drivers(); ++d) {
    s.drivers.push_back(peers.arms_of(d));
    s.driver_peers.push_back(peers.driver(d));
  }
  s.mocap_peer = peers.mocap();
  return s;
}

MocapNodeSettings MocapSettings(const net::ReceiveRules& rules) {
  MocapNodeSettings s;
  s.hub_peer = rules.peers.hub();
  s.sender_id = static_cast<uint16_t>(rules.peers.mocap());
  s.rules = rules;
  return s;
}

HubNodeSettings HubSettings(const DistributedPlantSettings& s, const net::ReceiveRules& rules) {
  const net::PeerMap& peers = rules.peers;
  HubNodeSettings hub;
  hub.rules = rules;
  hub.estimator = PlantEstimatorSettings(s.robot);
  // the frames are timed by the tracker's own stamps (its clock is the world's here), which the
  // network's jitter does not move
  hub.estimator.mocap_timing = MocapTiming::kCaptureTime;
  hub.control_peer = peers.control();
  hub.sender_id = static_cast<uint16_t>(peers.hub());
  return hub;
}

ControlNodeSettings ControlSettings(const net::ReceiveRules& rules, int arms) {
  const net::PeerMap& peers = rules.peers;
  ControlNodeSettings c;
  c.rules = rules;
  c.driver_peers.clear();
  for (int a = 0; a < arms; ++a) c.driver_peers.push_back(peers.driver(peers.DriverOf(a)));
  c.sender_id = static_cast<uint16_t>(peers.control());
  return c;
}

}  // namespace

DistributedPlant::DistributedPlant(const Task& task, const std::string& world_path, const DistributedPlantSettings& s)
    : planning_(task.model.get()),
      world_(world_path, s.robot.world, s.robot.sphere_cylinder),
      phantom_(&world_, s.robot.phantom),
      mocap_(world_.model(), world_.data(), s.robot.mocap),
      peers_(net::DefaultDriverArms(world_.num_arms())),
      rules_(Rules(peers_)),
      bus_(peers_.size()),
      world_node_(&world_, &phantom_, &mocap_, WorldSettings(rules_)),
      mocap_node_(MocapSettings(rules_)),
      hub_(task.model.get(), task.platform, HubSettings(s, rules_)),
      control_(task.model.get(), task.platform, ControlSettings(rules_, world_.num_arms())),
      buffer_(net::kMaxDatagramSize),
      applied_(task.model->nu, 0.0),
      access_(&world_) {
  const int arms = world_.num_arms(), drivers = peers_.num_drivers();
  const int world = peers_.world(), hub = peers_.hub(), control = peers_.control();
  if (!s.robot.encoder_calibration.empty() && static_cast<int>(s.robot.encoder_calibration.size()) != arms) {
    throw std::invalid_argument("DistributedPlantSettings: encoder_calibration must be empty or one per arm");
  }
  const std::vector<ModelArm>& planning_arms = task.platform.RequireArms("a distributed plant");
  for (int d = 0; d < drivers; ++d) {
    const std::vector<int>& mine = peers_.arms_of(d);
    const int peer = peers_.driver(d);
    std::vector<PdSettings> pd;
    for (int a : mine) pd.push_back(PlantPdSettings(s.robot, planning_arms.at(a)));
    DriverNodeSettings ds;
    ds.arms = mine;
    ds.servo = s.robot.servo;
    ds.hub_peer = hub;
    ds.sender_id = static_cast<uint16_t>(peer);
    ds.rules = rules_;
    robots_.push_back(std::make_unique<DeviceRobot>(mine, bus_.port(peer), world, static_cast<uint16_t>(peer), 1,
                                                    phantom_.sample_period(), rules_));
    drivers_.push_back(std::make_unique<DriverNode>(robots_.back().get(), pd, ds));
  }
  // the network's links take the faults; the drivers' links to their arms stay perfect
  if (s.network.any()) {
    for (int d = 0; d < drivers; ++d) {
      bus_.SetFaults(control, peers_.driver(d), s.network);
      bus_.SetFaults(peers_.driver(d), hub, s.network);
    }
    bus_.SetFaults(peers_.mocap(), hub, s.network);
    bus_.SetFaults(hub, control, s.network);
  }
  // the state at time 0: the encoders through the drivers and the hub to the control node
  mocap_.Capture(world_.time());
  bus_.now = world_.time();
  world_node_.SendEncoders(bus_.port(world));
  Exchange();
  // and, as the control process waits for it (processes/network_plant.h, Connect), until the
  // hub's estimate is valid (the cameras' first frames): the loop starts then, the drivers
  // damping their arms meanwhile. Planned from before, the first plan would start from the
  // state's zeros, every arm folded, and yank the arms.
  while (!control_.has_state()) {
    if (world_.time() > kMaxWaitForState) {
      throw std::runtime_error("DistributedPlant: the hub gave no valid estimate in " + std::to_string(kMaxWaitForState) + " s");
    }
    Step(nullptr);
  }
}

void DistributedPlant::Exchange() {
  const int drivers = num_drivers();
  net::MessageType type;
  int source = net::kUnknownSource;
  for (int d = 0; d < drivers; ++d) {
    const int peer = peers_.driver(d);
    for (size_t n; (n = bus_.Pop(peer, buffer_, &source)) > 0;) {
      const std::span<const uint8_t> datagram = std::span(buffer_).first(n);
      if (net::PeekType(datagram, &type) && type == net::MessageType::kEncoderSamples) {
        robots_[d]->Receive(datagram, source, bus_.now);
      } else {
        drivers_[d]->Receive(datagram, source, bus_.now, bus_.port(peer));
      }
    }
    drivers_[d]->Tick(bus_.port(peer));
  }
  const int mocap = peers_.mocap(), hub = peers_.hub();
  for (size_t n; (n = bus_.Pop(mocap, buffer_, &source)) > 0;) {
    mocap_node_.Receive(std::span(buffer_).first(n), source, bus_.now, bus_.port(mocap));
  }
  // the frames first, then the drivers' samples, as the hub took them when the world's frames
  // came to it directly
  for (size_t n; (n = bus_.Pop(mocap, hub, buffer_)) > 0;) hub_.Receive(std::span(buffer_).first(n), mocap, bus_.now);
  for (size_t n; (n = bus_.Pop(hub, buffer_, &source)) > 0;) hub_.Receive(std::span(buffer_).first(n), source, bus_.now);
  hub_.Tick(bus_.now, bus_.port(hub));
  for (size_t n; (n = bus_.Pop(peers_.control(), buffer_, &source)) > 0;) {
    control_.Receive(std::span(buffer_).first(n), source, bus_.now);
  }
}

void DistributedPlant::Observe(PlannerState* state) { control_.Observe(state); }

void DistributedPlant::Step(const Policy* policy) {
  bus_.now = world_.time();
  if (policy && !policy->empty()) {
    control_.Publish(*policy, bus_.now, bus_.port(peers_.control()));
    policy->Action(planning_, bus_.now, nullptr, applied_.data(), nullptr);
  }
  int source = net::kUnknownSource;
  for (size_t n; (n = bus_.Pop(peers_.world(), buffer_, &source)) > 0;) {
    world_node_.Receive(std::span(buffer_).first(n), source, bus_.now);
  }
  const int steps = static_cast<int>(std::lround(phantom_.sample_period() / world_.timestep()));
  for (int i = 0; i < steps; ++i) world_node_.Advance(bus_.port(peers_.world()));
  bus_.now = world_.time();
  world_node_.SendEncoders(bus_.port(peers_.world()));
  Exchange();
}

std::vector<ArmServoReport> DistributedPlant::servo_reports() const {
  std::vector<ArmServoReport> reports(world_.num_arms());
  for (int d = 0; d < num_drivers(); ++d) {
    const std::vector<int>& mine = peers_.arms_of(d);
    for (size_t i = 0; i < mine.size(); ++i) reports.at(mine[i]) = drivers_[d]->servo(static_cast<int>(i)).report();
  }
  return reports;
}

}  // namespace dexmpc
