/// \file
/// `dexmpc mocapd`: the motion-capture process. It takes the tracker's frames of unlabeled
/// points (here the world process's simulated cameras, at their 240 Hz) and sends each to the hub
/// as it comes, stamped on the tracker's clock; labeling and filtering are the hub's.
#pragma once

#include <cmath>
#include <string>

#include "dexmpc/processes/process_config.h"
#include "dexmpc/processes/stop_signal.h"

namespace dexmpc {

struct MocapProcessSettings {
  ProcessConfig config;
  double duration = INFINITY;  ///< s, then it ends
  std::string report;
};

int RunMocapProcess(const MocapProcessSettings& settings, StopSignal* stop);

}  // namespace dexmpc
