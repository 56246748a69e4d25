/// \file
/// An experiment: a script of target changes and world events, and the figures that judge the
/// run. Experiments are files (experiment_file.h, docs/experiment-format.md); the paper's four are
/// built in by name, as files under models/phantom_lift/experiments/, and the rotation task's
/// under models/phantom_rotate/experiments/.
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/experiment_file.h"

namespace dexmpc {

struct ScenarioResult {
  /// {"experiment": NAME, ...figures, "error_rms_mm": E, "checks": {...}, "passed": P}
  /// (experiment_figures.h), where E is the experiment's headline error and P is `passed`
  nlohmann::json figures;
  bool passed = false;  ///< the figures meet the experiment's thresholds
  std::string text() const { return figures.dump(); }
};

/// What an experiment asks of the command that runs it; empty or NaN: the command's own.
struct ExperimentSetup {
  std::string task, world;       ///< files
  std::optional<AgentMode> mode;
  double planner_latency = NAN;  ///< s
};

class Scenario {
 public:
  virtual ~Scenario() = default;
  virtual const std::string& name() const = 0;
  virtual const std::string& description() const = 0;
  virtual double duration() const = 0;
  virtual ExperimentSetup setup() const = 0;
  /// Called once per control period, before the plant steps.
  virtual void Script(double time, ClosedLoop& loop) = 0;
  /// The figures of a finished run.
  virtual ScenarioResult Summarize(const ClosedLoop& loop) const = 0;
};

/// Values of the experiment's events set from outside its file (experiment_file.h), e.g. the push
/// experiment's {"object-push", "force", 1.5}.
struct ScenarioSettings {
  std::vector<EventSetting> events;
};

/// A built-in experiment by name (ScenarioNames) or an experiment file by path. Throws InputError
/// for an unknown name, a file that is not an experiment (experiment_file.h), or settings that do
/// not fit it.
std::unique_ptr<Scenario> MakeScenario(const std::string& name_or_file, const ScenarioSettings& settings = {});
/// lift-drop, track, move-bases, push (the paper's), rotate-90
std::vector<std::string> ScenarioNames();
/// "lift-drop, track, ..., rotate-90": the names, for help texts.
std::string ScenarioNameList();
/// The file of a built-in experiment; InputError for a name that is none.
std::string BuiltInExperimentFile(const std::string& name);

}  // namespace dexmpc
