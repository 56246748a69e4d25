// The paper's experiments as named scenarios: a script of target changes and world events, and
// the figures that judge the run.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dexmpc/experiments/closed_loop.h"

namespace dexmpc {

struct ScenarioResult {
  // {"experiment": NAME, ...figures, "error_rms_mm": E, "passed": P}, where E is the experiment's
  // headline error (lift-drop: the worse hold; track: planar; move-bases and push: 3D distance
  // to the target from the first disturbance on) and P is `passed`; a figure that is not a
  // number (a recovery that never came) is null
  nlohmann::json figures;
  bool passed = false;  // the figures meet the scenario's targets
  std::string text() const { return figures.dump(); }
};

// The pushes of the `push` experiment. A direction is an azimuth in the horizontal plane
// (degrees from +x towards +y) and an elevation (degrees above it); the arm's push acts on its
// shin.
struct PushSettings {
  double object_force = 1.0, object_azimuth_deg = 0, object_elevation_deg = 0, object_time = 4.0;
  double arm_force = 0.5, arm_azimuth_deg = 0, arm_elevation_deg = -90, arm_time = 7.0;
  int arm = 1;
  double length = 0.2;  // seconds each push lasts
};

struct ScenarioSettings {
  PushSettings push;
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

// lift-drop, track, move-bases, push. Throws InputError for an unknown name or settings that do
// not fit the experiment (a push outside the run, the arm's push before the object's has ended,
// a negative force).
std::unique_ptr<Scenario> MakeScenario(const std::string& name, const ScenarioSettings& settings = {});
std::vector<std::string> ScenarioNames();

}  // namespace dexmpc
