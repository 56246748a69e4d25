/// \file
/// `dexmpc launch EXPERIMENT`: the whole distributed system on one host. It starts the world,
/// the drivers, the mocap and the hub, then the control process running the experiment; waits
/// (bounded) for it to finish; stops every process cleanly (SIGTERM, then SIGKILL after a grace
/// period) at the end, on a process's failure, or on SIGINT/SIGTERM to itself; and writes the
/// experiment's log directory (the control process's, as in one process) with summary.json
/// extended by every process's report (loop rate, period jitter, drop counters). The restart
/// test (LaunchSettings::control_kill) kills the control process during the run and may start a
/// new one.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dexmpc/experiments/run_options.h"
#include "dexmpc/processes/process_config.h"
#include "dexmpc/processes/stop_signal.h"

namespace dexmpc {

/// The restart test's intervention: the control process is killed (SIGKILL) `at` seconds after
/// its run started, and with a finite restart_after a new one starts that long later with its log
/// in log_dir/restart. A production launch has none.
struct ControlKill {
  double at = NAN;
  double restart_after = NAN;  ///< NaN: no new control process
};

struct LaunchSettings {
  std::string program;      ///< the dexmpc executable the processes run
  std::string experiment;   ///< its name (the control process runs it)
  double duration = 0;      ///< the experiment's (s): bounds the wait
  std::string config_path;  ///< given to every process ("": the defaults)
  ProcessConfig config;     ///< read from it, for the arms and the timeouts
  std::string task_path;
  /// Forwarded through the run options' table (RunOptionArguments): the world's and the
  /// controller's options to every process, the planner's to the control process.
  RunOptions run;
  int control_nice = 10;  ///< the control process's --nice
  int rt_priority = 20;   ///< the other processes' --rt-priority (0: normal priority)
  std::string log_dir;
  std::optional<ControlKill> control_kill;
};

/// The run options a process of the set is given (from s.run through the table): the world's and
/// the controller's, and for the control process the planner's too.
std::vector<std::string> ForwardedRunArguments(const LaunchSettings& s, bool control);

/// Runs the set; returns the exit status (0: the experiment ran to its end) and fills *summary
/// (also written to log_dir/summary.json). Throws std::runtime_error when a process cannot start.
int Launch(const LaunchSettings& settings, StopSignal* stop, nlohmann::json* summary);

}  // namespace dexmpc
