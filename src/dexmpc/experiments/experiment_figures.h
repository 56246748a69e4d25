// The figures that judge a finished run (experiment_file.h's [[figure]]s and [[flag]]s), from the
// loop's samples of the world's truth.
//
// The summary is {"experiment": NAME, FIGURE: value..., FLAG: bool..., "checks": {FIGURE:
// {"below" or "at_most": limit, "met": bool}...}, "passed": every check met}, plus the estimator's
// figures when the plant has one (world truth against the estimate over the whole run, not among
// the checks) and, for a real-time run, its update rate and lag. A value that is not a number (a
// recovery that never came) is null and meets no threshold.
#pragma once

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/experiment_file.h"
#include "dexmpc/experiments/scenario.h"

namespace dexmpc {

ScenarioResult SummarizeExperiment(const ExperimentSpec& spec, const ClosedLoop& loop);

}  // namespace dexmpc
