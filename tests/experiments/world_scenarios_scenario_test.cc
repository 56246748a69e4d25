// The paper's experiments on the world model (0.17 kg links, stiff contacts, 1 ms steps) through
// the simulated Phantoms and their PD controllers, in lockstep at 20 ms planner latency: the
// figures of issues 4 (robot) and 5 (estimation). The planner plans on the planning model and
// sees only what the encoders and the motion capture give, unless a test says otherwise.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "../common/world_loop.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

// The controller's figures on an exactly calibrated robot: the world's hidden kinematic errors off
// (calibration has its own closed-loop test, calibrated_loop_scenario_test.cc).
ScenarioResult RunOnWorld(const std::string& name, const RobotPlantSettings& plant_settings = ExactlyCalibratedRobot()) {
  return RunScenarioOnWorld(LoadTask(kLift), name, plant_settings);
}

// The estimate's error against the world's truth over the run: the estimator's target,
// 1 mm RMS for the position (not among the figures behind `passed`, which judge the control).
void ExpectEstimateWithinAMillimetre(const ScenarioResult& r) {
  EXPECT_LT(Figure(r, "estimate_position_rms_mm"), 1.0) << r.text();
  EXPECT_LT(Figure(r, "estimate_orientation_rms_deg"), 2.0) << r.text();
}

// The control figures of each experiment, on either state: their targets are the
// experiment's own (its file, models/phantom_lift/experiments/), judged once, in `passed`.
void ExpectTargetsMet(const ScenarioResult& r) { EXPECT_TRUE(r.passed) << r.text(); }

// The loop on true object state: the arms from the encoders, the object's and bases' true poses.
RobotPlantSettings TrueObjectPose() {
  RobotPlantSettings settings = ExactlyCalibratedRobot();
  settings.estimate = false;
  return settings;
}

// Each of the paper's experiments, on the estimated state and on the true poses.
class WorldScenarios : public ::testing::TestWithParam<const char*> {};

TEST_P(WorldScenarios, MeetsItsTargetsOnEstimatedState) {
  const ScenarioResult r = RunOnWorld(GetParam());
  ExpectTargetsMet(r);
  ExpectEstimateWithinAMillimetre(r);
}

TEST_P(WorldScenarios, MeetsItsTargetsOnTheTruePoses) { ExpectTargetsMet(RunOnWorld(GetParam(), TrueObjectPose())); }

INSTANTIATE_TEST_SUITE_P(Experiments, WorldScenarios, ::testing::Values("lift-drop", "track", "move-bases", "push"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

// A slow planner: plans 35 ms apart, each from a state 35 ms old. With the plan switches blended
// at the PD controllers (robot/plan_switch_blend.h, the default) lift-drop holds (seeds 1-12: 12
// of 12, against 3 of 12 with the switches at once: docs/sweep.md).
TEST(WorldScenariosSlowPlanner, LiftDropHoldsAtThirtyFiveMillisecondsOfPlannerLatency) {
  const ScenarioResult r = RunScenarioOnWorld(LoadTask(kLift), "lift-drop", ExactlyCalibratedRobot(), 0.035);
  ExpectTargetsMet(r);
}

}  // namespace
}  // namespace dexmpc
