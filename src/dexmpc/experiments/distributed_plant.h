/// \file
/// The plant of the distributed system, in one process and in lockstep: the nodes of the separate
/// processes (world, two-arm drivers, hub, control: src/dexmpc/distributed, world/world_node.h)
/// wired by an in-memory bus instead of UDP, so that the experiments run on them unchanged and
/// repeat to the bit, with the faults of a bad network on its links.
///
/// The nodes are numbered as the processes are (net/peer_map.h), two arms per driver, and their
/// receivers check what they take as the processes' do (net/receive_filter.h), without a key.
/// The mocap node passes the cameras' frames on to the hub within the same period.
///
/// Per control period (1 ms): the control node sends a new plan's setpoints to the drivers; the
/// world takes the drivers' newest motor commands, steps and sends the cameras' frames to the hub;
/// the world latches the encoders and sends them to the drivers; each driver runs its PD loop on
/// its newest setpoints (or damps) and sends its commands to the world and its samples to the
/// hub; the hub estimates and sends the state to the control node, which the planner observes.
/// The links between the world and the drivers stand for the drivers' own connection to their
/// arms and stay perfect; the others (control -> drivers, drivers -> hub, cameras -> hub,
/// hub -> control) take `network`'s faults.
#pragma once

#include <memory>
#include <vector>

#include "dexmpc/distributed/control_node.h"
#include "dexmpc/distributed/device_robot.h"
#include "dexmpc/distributed/driver_node.h"
#include "dexmpc/distributed/hub_node.h"
#include "dexmpc/distributed/mocap_node.h"
#include "dexmpc/net/peer_map.h"
#include "dexmpc/experiments/plant.h"
#include "dexmpc/experiments/robot_plant.h"
#include "dexmpc/experiments/world_access.h"
#include "dexmpc/net/memory_bus.h"
#include "dexmpc/task/task.h"
#include "dexmpc/world/world_node.h"

namespace dexmpc {

struct DistributedPlantSettings {
  /// the world, the drivers' PD gains and robot-rate loop, the cameras, the estimator, the
  /// encoders' calibration, as in one process (estimate is always true)
  RobotPlantSettings robot;
  net::FaultSettings network;  ///< the faults of every network link
};

class DistributedPlant : public Plant {
 public:
  /// Throws like RobotPlant.
  DistributedPlant(const Task& task, const std::string& world_path, const DistributedPlantSettings& settings);

  double time() const override { return world_.time(); }
  double control_period() const override { return phantom_.sample_period(); }
  void Observe(PlannerState* state) override;
  ObjectParameters identified_object() const override { return control_.identified_object(); }
  void Step(const Policy* policy) override;
  const double* applied_controls() const override { return applied_.data(); }
  bool has_estimator() const override { return true; }
  std::vector<ArmServoReport> servo_reports() const override;
  SimulationAccess* simulation() override { return &access_; }

  const DriverNode& driver(int i) const { return *drivers_.at(i); }
  const HubNode& hub() const { return hub_; }
  const ControlNode& control() const { return control_; }
  const WorldNode& world_node() const { return world_node_; }
  int num_drivers() const { return static_cast<int>(drivers_.size()); }

 private:
  // The drivers, the hub and the control node take what is due and answer.
  void Exchange();

  const mjModel* planning_;
  SimulatedWorld world_;
  SimulatedPhantom phantom_;
  SimulatedMocap mocap_;
  net::PeerMap peers_;  // the processes' numbering, with their default drivers
  net::ReceiveRules rules_;
  net::MemoryBus bus_;
  WorldNode world_node_;
  MocapNode mocap_node_;
  std::vector<std::unique_ptr<DeviceRobot>> robots_;
  std::vector<std::unique_ptr<DriverNode>> drivers_;
  HubNode hub_;
  ControlNode control_;
  std::vector<uint8_t> buffer_;
  std::vector<double> applied_;
  SimulatedWorldAccess access_;
};

}  // namespace dexmpc
