/// \file
/// An experiment run as `dexmpc experiment` runs it (and dexmpc.run_experiment from Python): the
/// experiment's task, world, mode and planner latency wherever the caller left them open, the
/// plant and agent the options make, the closed loop over the experiment's duration with its
/// script, its summary written to the log.
#pragma once

#include <functional>
#include <string>

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/loop_agent.h"
#include "dexmpc/experiments/plant_factory.h"
#include "dexmpc/experiments/scenario.h"

namespace dexmpc {

struct ExperimentRunSettings {
  std::string task;   ///< "": the experiment's, else models/phantom_lift/task.xml
  PlantOptions plant;  ///< plant.world "": the experiment's, else the task's
  LoopOptions loop;    ///< loop.mode none and loop.latency NaN: the experiment's, else the defaults
  std::string log;     ///< a log directory; "": none
  std::function<bool()> stop;  ///< polled every control period: true ends the run early
  bool check_only = false;     ///< make the task, agent, plant and loop, run nothing, write nothing
};

struct ExperimentRunResult {
  ScenarioResult result;
  RealTimeReport real_time;  ///< all zero in lockstep
  std::string log;           ///< the log directory written, "" for none
  /// the run ended early (settings.stop): its summary has "interrupted": true and has not passed
  bool interrupted = false;
};

/// Fills what `settings` leaves open from the experiment's setup (above).
ExperimentRunSettings ResolveExperimentSettings(const Scenario& scenario, ExperimentRunSettings settings);

/// Runs it. `each_period` (may be empty) is called every control period after the script, with the
/// simulated time (a progress line). Throws InputError as the task, plant and experiment do, and as
/// the log's writes (a full disk: RunLog).
ExperimentRunResult RunExperiment(Scenario& scenario, const ExperimentRunSettings& settings,
                                  const std::function<void(double)>& each_period = {});

}  // namespace dexmpc
