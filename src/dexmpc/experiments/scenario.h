// The paper's experiments as named scenarios: a script of target changes and world events, and
// the figures that judge the run.
#pragma once

#include <string>
#include <vector>

#include "dexmpc/experiments/closed_loop.h"

namespace dexmpc {

struct ScenarioResult {
  std::string json;  // one JSON object: {"experiment": NAME, ...figures}
  bool passed = false;  // the figures meet the scenario's targets
};

class Scenario {
 public:
  virtual ~Scenario() = default;
  virtual const char* name() const = 0;
  virtual const char* description() const = 0;
  virtual double duration() const = 0;
  // Called once per control period, before the plant steps.
  virtual void Script(double time, ClosedLoop& loop) = 0;
  // The figures of a finished run.
  virtual ScenarioResult Summarize(const ClosedLoop& loop) const = 0;
};

// lift-drop, track, move-bases, push. Throws InputError for an unknown name.
std::unique_ptr<Scenario> MakeScenario(const std::string& name);
std::vector<std::string> ScenarioNames();

}  // namespace dexmpc
