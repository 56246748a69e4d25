/// \file
/// The control process's plant (`dexmpc control`): the controller's side of the distributed
/// system. The hub's state comes in over UDP and each new plan's setpoints go out to the drivers
/// (distributed/control_node.h); when the world is simulated, its truth and the script's events
/// go through a RemoteWorld (simulation()). A real robot's control process runs the same plant
/// without the RemoteWorld.
///
/// Clocks: the plant runs on the hub's clock (the arms', mapped by clock_sync.h) and counts its
/// own time from when it first heard a state (Connect): time() is k control periods from there,
/// so a run's script and log start at 0 as in one process, and a restarted control process starts
/// its task again from the world as it finds it.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "dexmpc/distributed/control_node.h"
#include "dexmpc/experiments/plant.h"
#include "dexmpc/processes/clock_sync.h"
#include "dexmpc/processes/loop_stats.h"
#include "dexmpc/processes/process_config.h"
#include "dexmpc/processes/remote_world.h"
#include "dexmpc/processes/stop_signal.h"
#include "dexmpc/processes/udp_link.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

struct NetworkPlantSettings {
  ProcessConfig config;
  double control_period = 0.001;  ///< s
  /// the simulated world's mirror; nullopt: real hardware (no truth, no scripted events)
  std::optional<RemoteWorldSettings> world;
};

class NetworkPlant : public Plant {
 public:
  /// Binds the control port (throws net::NetError naming it).
  NetworkPlant(const Task& task, const NetworkPlantSettings& settings);

  /// Waits up to timeout_s for the hub's first state (and the world's, when simulated); false on
  /// timeout or stop. Time 0 is then.
  bool Connect(double timeout_s, StopSignal* stop);

  double time() const override { return steps_ * settings_.control_period; }
  double control_period() const override { return settings_.control_period; }
  void Observe(PlannerState* state) override;
  ObjectParameters identified_object() const override { return control_.identified_object(); }
  void Step(const Policy* policy) override;
  const double* applied_controls() const override { return applied_.data(); }
  bool has_estimator() const override { return true; }
  SimulationAccess* simulation() override { return world_ ? world_.get() : nullptr; }

  /// Whether the newest state is fresh (its age within the config's state_timeout).
  bool state_fresh() const { return fresh_; }
  const ControlNode& node() const { return control_; }
  nlohmann::json Report() const;

 private:
  void Drain();
  double PlatformNow() const;

  const mjModel* planning_;
  NetworkPlantSettings settings_;
  int hub_peer_;  // whose datagrams set hub_clock_
  UdpLink link_;
  ControlNode control_;
  net::ReceiveFilter gate_;  // which of the hub's datagrams may set hub_clock_
  uint64_t refusals_reported_ = 0;
  std::unique_ptr<RemoteWorld> world_;
  ClockSync hub_clock_;
  net::Header header_;
  net::Payload payload_;
  std::vector<uint8_t> buffer_;
  std::vector<double> applied_;
  int64_t steps_ = 0;
  double origin_ = 0;
  bool fresh_ = false, started_ = false;
  uint64_t stale_reports_ = 0;
  LoopStats loop_;
};

}  // namespace dexmpc
