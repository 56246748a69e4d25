#include "dexmpc/experiments/distributed_plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dexmpc {
namespace {

constexpr double kMaxWaitForState = 1.0;  // s of world time
constexpr int kArmsPerDriver = 2;
// the peers on the bus: the world, the drivers 1 .. D, the hub, the control node
constexpr int kWorld = 0;
int DriverPeer(int d) { return 1 + d; }
int NumDrivers(int arms) { return (arms + kArmsPerDriver - 1) / kArmsPerDriver; }
int HubPeer(int drivers) { return 1 + drivers; }
int ControlPeer(int drivers) { return 2 + drivers; }

std::vector<int> ArmsOf(int driver, int arms) {
  std::vector<int> out;
  for (int a = driver * kArmsPerDriver; a < std::min(arms, (driver + 1) * kArmsPerDriver); ++a) out.push_back(a);
  return out;
}

WorldNodeSettings WorldSettings(int arms) {
  WorldNodeSettings s;
  s.drivers.clear();
  s.driver_peers.clear();
  for (int d = 0; d < NumDrivers(arms); ++d) {
    s.drivers.push_back(ArmsOf(d, arms));
    s.driver_peers.push_back(DriverPeer(d));
  }
  s.mocap_peer = HubPeer(NumDrivers(arms));  // the cameras' frames, straight to the hub
  return s;
}

HubNodeSettings HubSettings(const DistributedPlantSettings& s, int drivers) {
  HubNodeSettings hub;
  hub.estimator = PlantEstimatorSettings(s.robot);
  // the frames are timed by the tracker's own stamps (its clock is the world's here), which the
  // network's jitter does not move
  hub.estimator.mocap_timing = MocapTiming::kCaptureTime;
  hub.control_peer = ControlPeer(drivers);
  return hub;
}

ControlNodeSettings ControlSettings(const DistributedPlantSettings& s, int arms) {
  ControlNodeSettings c;
  c.driver_peers.clear();
  for (int a = 0; a < arms; ++a) c.driver_peers.push_back(DriverPeer(a / kArmsPerDriver));
  c.feedforward = {s.robot.feedforward, s.robot.contact_feedforward};
  return c;
}

}  // namespace

DistributedPlant::DistributedPlant(const Task& task, const std::string& world_path, const DistributedPlantSettings& s)
    : planning_(task.model.get()),
      world_(world_path, s.robot.world, s.robot.sphere_cylinder),
      phantom_(&world_, s.robot.phantom),
      mocap_(world_.model(), world_.data(), s.robot.mocap),
      bus_(ControlPeer(NumDrivers(world_.num_arms())) + 1),
      world_node_(&world_, &phantom_, &mocap_, WorldSettings(world_.num_arms())),
      hub_(task.model.get(), task.platform, HubSettings(s, NumDrivers(world_.num_arms()))),
      control_(task.model.get(), task.platform, ControlSettings(s, world_.num_arms())),
      buffer_(net::kMaxDatagramSize),
      applied_(task.model->nu, 0.0),
      access_(&world_) {
  const int arms = world_.num_arms(), drivers = NumDrivers(arms);
  if (!s.robot.encoder_calibration.empty() && static_cast<int>(s.robot.encoder_calibration.size()) != arms) {
    throw std::invalid_argument("DistributedPlantSettings: encoder_calibration must be empty or one per arm");
  }
  const std::vector<ModelArm>& planning_arms = task.platform.RequireArms("a distributed plant");
  for (int d = 0; d < drivers; ++d) {
    const std::vector<int> mine = ArmsOf(d, arms);
    std::vector<PdSettings> pd;
    // the setpoints' torques are the feedforward, composed by the control node
    for (int a : mine) pd.push_back(PlantPdSettings(s.robot, planning_arms.at(a)));
    DriverNodeSettings ds;
    ds.arms = mine;
    ds.hub_peer = HubPeer(drivers);
    ds.sender_id = static_cast<uint16_t>(DriverPeer(d));
    ds.plan_blend = s.robot.plan_blend;
    robots_.push_back(std::make_unique<DeviceRobot>(mine, bus_.port(DriverPeer(d)), kWorld,
                                                    static_cast<uint16_t>(DriverPeer(d)), 1, phantom_.sample_period()));
    drivers_.push_back(std::make_unique<DriverNode>(robots_.back().get(), pd, ds));
  }
  // the network's links take the faults; the drivers' links to their arms stay perfect
  if (s.network.any()) {
    for (int d = 0; d < drivers; ++d) {
      bus_.SetFaults(ControlPeer(drivers), DriverPeer(d), s.network);
      bus_.SetFaults(DriverPeer(d), HubPeer(drivers), s.network);
    }
    bus_.SetFaults(kWorld, HubPeer(drivers), s.network);
    bus_.SetFaults(HubPeer(drivers), ControlPeer(drivers), s.network);
  }
  // the state at time 0: the encoders through the drivers and the hub to the control node
  mocap_.Capture(world_.time());
  bus_.now = world_.time();
  world_node_.SendEncoders(bus_.port(kWorld));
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
  for (int d = 0; d < drivers; ++d) {
    for (size_t n; (n = bus_.Pop(DriverPeer(d), buffer_)) > 0;) {
      const std::span<const uint8_t> datagram = std::span(buffer_).first(n);
      if (net::PeekType(datagram, &type) && type == net::MessageType::kEncoderSamples) {
        robots_[d]->Receive(datagram, bus_.now);
      } else {
        drivers_[d]->Receive(datagram, bus_.now);
      }
    }
    drivers_[d]->Tick(bus_.port(DriverPeer(d)));
  }
  for (size_t n; (n = bus_.Pop(HubPeer(drivers), buffer_)) > 0;) hub_.Receive(std::span(buffer_).first(n), bus_.now);
  hub_.Tick(bus_.now, bus_.port(HubPeer(drivers)));
  for (size_t n; (n = bus_.Pop(ControlPeer(drivers), buffer_)) > 0;) {
    control_.Receive(std::span(buffer_).first(n), bus_.now);
  }
}

void DistributedPlant::Observe(PlannerState* state) { control_.Observe(state); }

void DistributedPlant::Step(const Policy* policy) {
  bus_.now = world_.time();
  if (policy && !policy->empty()) {
    control_.Publish(*policy, bus_.now, bus_.port(ControlPeer(num_drivers())));
    policy->Action(planning_, bus_.now, nullptr, applied_.data(), nullptr);
  }
  for (size_t n; (n = bus_.Pop(kWorld, buffer_)) > 0;) world_node_.Receive(std::span(buffer_).first(n), bus_.now);
  const int steps = static_cast<int>(std::lround(phantom_.sample_period() / world_.timestep()));
  for (int i = 0; i < steps; ++i) world_node_.Advance(bus_.port(kWorld));
  bus_.now = world_.time();
  world_node_.SendEncoders(bus_.port(kWorld));
  Exchange();
}

}  // namespace dexmpc
