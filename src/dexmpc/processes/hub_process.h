/// \file
/// `dexmpc hub`: the estimation hub (distributed/hub_node.h) as a process. It fuses the drivers'
/// encoder streams and the mocap's frames and sends the state to the control process at its
/// rate (1 kHz). It keeps the clock offset of every sender (clock_sync.h) and runs on the arms'
/// clock: its `now` is the first driver's clock, as the samples' times are.
#pragma once

#include <cmath>
#include <string>

#include "dexmpc/estimation/state_estimator.h"
#include "dexmpc/processes/process_config.h"
#include "dexmpc/processes/stop_signal.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

struct HubProcessSettings {
  ProcessConfig config;
  StateEstimatorSettings estimator;  ///< the encoders' calibration included
  double duration = INFINITY;
  std::string report;
};

int RunHubProcess(const Task& task, const HubProcessSettings& settings, StopSignal* stop);

}  // namespace dexmpc
