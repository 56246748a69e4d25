// The paper's experiments on the planning model as its own world (lockstep): they meet their
// targets (judged in one place, the scenario's `passed`).
#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/experiments/torque_plant.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {
namespace {

ScenarioResult RunScenario(const std::string& name) {
  const Task task = LoadTask(std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml");
  std::unique_ptr<Scenario> scenario = MakeScenario(name);
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 2);
  Agent agent(&planner, AgentSettings{});
  TorquePlant plant(task);
  ClosedLoopSettings settings;
  settings.duration = scenario->duration();
  ClosedLoop loop(task, &plant, &agent, settings);
  loop.Run([&](double t, ClosedLoop& l) { scenario->Script(t, l); });
  return scenario->Summarize(loop);
}

TEST(Scenarios, LiftDropHoldsBothTimes) {
  const ScenarioResult r = RunScenario("lift-drop");
  EXPECT_TRUE(r.passed) << r.text();
}

TEST(Scenarios, TrackFollowsTheCircle) {
  const ScenarioResult r = RunScenario("track");
  EXPECT_TRUE(r.passed) << r.text();
}

TEST(Scenarios, UnknownNameIsAnError) { EXPECT_THROW(MakeScenario("juggle"), InputError); }

}  // namespace
}  // namespace dexmpc
