/// \file
/// The figures that judge a finished run (experiment_file.h's [[figure]]s and [[flag]]s), from the
/// loop's samples of the world's truth.
///
/// The summary is {"experiment": NAME, FIGURE: value..., FLAG: bool..., "checks": {FIGURE:
/// {"below" or "at_most": limit, "met": bool}...}, "passed": every check met}, plus the estimator's
/// figures when the plant has one (world truth against the estimate over the whole run, not among
/// the checks), for a real-time run its update rate and lag, and for a plant with drivers
/// "driver_limit_ticks" (every arm's limit counts summed: 0 when no limit changed anything) and
/// "arms" (ArmServoJson). A value that is not a number (a
/// recovery that never came) is null and meets no threshold.
#pragma once

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/experiment_file.h"
#include "dexmpc/experiments/scenario.h"

namespace dexmpc {

/// Per arm: {"damped_ticks", "damping_onsets", "limits": {"range", "slew", "velocity_target",
/// "velocity_cut", "velocity_cut_onsets", "saturated"}} (robot/command_limits.h's counts).
nlohmann::json ArmServoJson(const std::vector<ArmServoReport>& reports);
/// Every arm's limit counts summed (0: no limit changed a target or a torque).
uint64_t LimitTicks(const std::vector<ArmServoReport>& reports);

ScenarioResult SummarizeExperiment(const ExperimentSpec& spec, const ClosedLoop& loop);

}  // namespace dexmpc
