// The paper's experiments on the world model (0.17 kg links, stiff contacts, 1 ms steps) through
// the simulated Phantoms and their PD controllers, in lockstep at 20 ms planner latency: the
// figures of issues 4 (robot) and 5 (estimation). The planner plans on the planning model and
// sees only what the encoders and the motion capture give, unless a test says otherwise.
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

// The estimate's error against the world's truth over the run: the motion-capture issue's target,
// 1 mm RMS for the position.
void ExpectEstimateWithinAMillimetre(const ScenarioResult& r) {
  EXPECT_LT(Figure(r, "estimate_position_rms_mm"), 1.0) << r.json;
  EXPECT_LT(Figure(r, "estimate_orientation_rms_deg"), 2.0) << r.json;
  EXPECT_NE(r.json.find("\"estimate_within_1mm\": true"), std::string::npos) << r.json;
}

// The control figures of each experiment (issue 4), on either state.
void ExpectLiftDropFigures(const ScenarioResult& r) {
  EXPECT_TRUE(r.passed) << r.json;
  EXPECT_LT(Figure(r, "hold1_rms_mm"), 5.0) << r.json;
  EXPECT_LT(Figure(r, "hold2_rms_mm"), 5.0) << r.json;
  EXPECT_NE(r.json.find("\"never_dropped\": true"), std::string::npos) << r.json;
}

void ExpectTrackFigures(const ScenarioResult& r) {
  EXPECT_TRUE(r.passed) << r.json;
  EXPECT_LT(Figure(r, "track_planar_rms_mm"), 10.0) << r.json;
}

void ExpectMoveBasesFigures(const ScenarioResult& r) {
  EXPECT_TRUE(r.passed) << r.json;
  EXPECT_LE(Figure(r, "recovered_after_s"), 2.0) << r.json;
}

void ExpectPushFigures(const ScenarioResult& r) {
  EXPECT_TRUE(r.passed) << r.json;
  EXPECT_LE(Figure(r, "object_push_recovered_after_s"), 2.0) << r.json;
  EXPECT_LE(Figure(r, "arm_push_recovered_after_s"), 2.0) << r.json;
}

// Issue 4's loop: the arms from the encoders, the object's and bases' true poses.
RobotPlantSettings TrueObjectPose() {
  RobotPlantSettings settings = ExactlyCalibratedRobot();
  settings.estimate = false;
  return settings;
}

TEST(WorldScenarios, LiftDropHoldsBothTimesOnEstimatedState) {
  const ScenarioResult r = RunOnWorld("lift-drop");
  ExpectLiftDropFigures(r);
  ExpectEstimateWithinAMillimetre(r);
}

TEST(WorldScenarios, LiftDropHoldsBothTimesOnTheTrueObjectPose) {
  ExpectLiftDropFigures(RunOnWorld("lift-drop", TrueObjectPose()));
}

TEST(WorldScenarios, TrackFollowsTheCircleOnEstimatedState) {
  const ScenarioResult r = RunOnWorld("track");
  ExpectTrackFigures(r);
  ExpectEstimateWithinAMillimetre(r);
}

TEST(WorldScenarios, TrackFollowsTheCircleOnTheTrueObjectPose) {
  ExpectTrackFigures(RunOnWorld("track", TrueObjectPose()));
}

TEST(WorldScenarios, MovedBasesAreLearnedOnEstimatedState) {
  const ScenarioResult r = RunOnWorld("move-bases");
  ExpectMoveBasesFigures(r);
  ExpectEstimateWithinAMillimetre(r);
}

TEST(WorldScenarios, MovedBasesRecoverOnTheTrueBasePoses) {
  ExpectMoveBasesFigures(RunOnWorld("move-bases", TrueObjectPose()));
}

TEST(WorldScenarios, RecoversFromPushesOnEstimatedState) {
  const ScenarioResult r = RunOnWorld("push");
  ExpectPushFigures(r);
  ExpectEstimateWithinAMillimetre(r);
}

TEST(WorldScenarios, RecoversFromPushesOnTheTrueObjectPose) {
  ExpectPushFigures(RunOnWorld("push", TrueObjectPose()));
}

}  // namespace
}  // namespace dexmpc
