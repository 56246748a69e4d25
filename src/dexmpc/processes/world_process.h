/// \file
/// `dexmpc world`: the simulated world in real time, standing in for the arms and the cameras.
/// Every millisecond of the wall clock (the Phantoms' sample period) it takes the drivers' newest
/// motor commands, steps the world, and sends each driver its arms' encoder samples and the mocap
/// process the cameras' frames (world/world_node.h). For the experiment's script it takes the
/// scripted events (net::WorldCommand) and sends its true state (net::WorldState) to the control
/// process at the same rate. Until the first event (kStart) it stands still. On real hardware
/// this process does not exist.
#pragma once

#include <cmath>
#include <string>

#include "dexmpc/experiments/simulation_access.h"
#include "dexmpc/net/messages.h"
#include "dexmpc/processes/process_config.h"
#include "dexmpc/processes/stop_signal.h"
#include "dexmpc/world/simulated_mocap.h"
#include "dexmpc/world/simulated_phantom.h"
#include "dexmpc/world/world_variation.h"

namespace dexmpc {

struct WorldProcessSettings {
  ProcessConfig config;
  std::string world_path;
  WorldVariation variation;
  /// the world model's fingertip-lip collision (core/sphere_cylinder_collision.h)
  SphereCylinderCollider sphere_cylinder = SphereCylinderCollider::kAnalytic;
  SimulatedPhantomSettings phantom;
  SimulatedMocapSettings mocap;
  double duration = INFINITY;  ///< s of world time, then it ends
  std::string report;          ///< the JSON report's path ("": none)
};

/// Runs until `stop` or the duration; returns the exit status. Throws net::NetError (a port in
/// use) or InputError (the world model) before it starts.
int RunWorldProcess(const WorldProcessSettings& settings, StopSignal* stop);

/// Applies a script's command (net/messages.h) to the world; returns false, changing nothing, for
/// one the world cannot carry out: an arm or a body it does not have, a value that is not finite.
/// m is the world's model, num_arms its arms.
bool ApplyWorldCommand(const net::WorldCommand& command, SimulationAccess* access, const mjModel* m, int num_arms);

}  // namespace dexmpc
