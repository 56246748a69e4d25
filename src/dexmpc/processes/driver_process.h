/// \file
/// `dexmpc robotd --arms 0,1`: one robot driver process, up to two arms (distributed/
/// driver_node.h): each new encoder sample from its arms runs their PD loops on the newest
/// setpoints from the control process (or damps them when none came within the timeout) and sends
/// the samples to the hub. On this platform its arms are the world process's (DeviceRobot); a real
/// driver puts its Phantoms' Robot there and nothing else changes.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "dexmpc/processes/process_config.h"
#include "dexmpc/processes/stop_signal.h"
#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/robot/arm_servo.h"

namespace dexmpc {

struct DriverProcessSettings {
  ProcessConfig config;
  int driver = 0;            ///< which of the config's drivers (its port and arms)
  std::vector<PdSettings> pd;  ///< one per arm of the driver, in its order
  /// the arms' robot-rate loop (its setpoint_timeout and limits are the config's)
  ArmServoSettings servo;
  double duration = INFINITY;  ///< s of the process's clock, then it ends
  std::string report;
};

int RunDriverProcess(const DriverProcessSettings& settings, StopSignal* stop);

}  // namespace dexmpc
