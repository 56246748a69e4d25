// `dexmpc launch EXPERIMENT`: the whole distributed system on one host. It starts the world,
// the drivers, the mocap and the hub, then the control process running the experiment; waits
// (bounded) for it to finish; stops every process cleanly (SIGTERM, then SIGKILL after a grace
// period) at the end, on a process's failure, or on SIGINT/SIGTERM to itself; and writes the
// experiment's log directory (the control process's, as in one process) with summary.json
// extended by every process's report (loop rate, period jitter, drop counters). Optionally it
// kills the control process during the run and starts a new one (the restart test).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dexmpc/processes/process_config.h"
#include "dexmpc/processes/stop_signal.h"

namespace dexmpc {

struct LaunchSettings {
  std::string program;      // the dexmpc executable the processes run
  std::string experiment;   // its name (the control process runs it)
  double duration = 0;      // the experiment's (s): bounds the wait
  std::string config_path;  // given to every process ("": the defaults)
  ProcessConfig config;     // read from it, for the arms and the timeouts
  std::string task_path;
  std::vector<std::string> process_arguments;  // to every process (world and controller options)
  std::vector<std::string> control_arguments;  // to the control process (the planner's options)
  std::vector<std::string> loop_arguments;     // to the others (their scheduling)
  std::string log_dir;
  // The restart test: the control process is killed (SIGKILL) this long after its run started
  // (NaN: never), and a new one starts restart_after later (NaN: none) with its log in
  // log_dir/restart.
  double kill_control_at = NAN;
  double restart_after = NAN;
};

// Runs the set; returns the exit status (0: the experiment ran to its end) and fills *summary
// (also written to log_dir/summary.json). Throws std::runtime_error when a process cannot start.
int Launch(const LaunchSettings& settings, StopSignal* stop, nlohmann::json* summary);

}  // namespace dexmpc
