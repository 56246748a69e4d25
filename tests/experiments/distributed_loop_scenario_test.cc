// The experiments on the distributed system's nodes (experiments/distributed_plant.h), in
// lockstep: the same figures as in one process, over a perfect network and with 10 % loss and
// 5 ms jitter on every network link (the target: the object within a centimetre).
#include <gtest/gtest.h>

#include "../common/world_loop.h"
#include "dexmpc/experiments/distributed_plant.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

ScenarioResult RunDistributed(const std::string& name, const net::FaultSettings& network) {
  const Task task = LoadTask(kLift);
  DistributedPlantSettings settings;
  settings.robot = ExactlyCalibratedRobot();
  settings.network = network;
  DistributedPlant plant(task, task.world_path, settings);
  ScenarioResult result = RunScenario(task, name, &plant);
  // every driver heard most of its setpoints (two arms, 600 plans), nothing was refused
  for (int d = 0; d < plant.num_drivers(); ++d) EXPECT_GT(plant.driver(d).status().setpoints, 500u);
  EXPECT_EQ(plant.hub().status().rejected_inputs, 0u);
  EXPECT_EQ(plant.control().status().mismatched_states, 0u);
  return result;
}

TEST(DistributedLoop, LiftDropMeetsItsFiguresOverAPerfectNetwork) {
  const ScenarioResult r = RunDistributed("lift-drop", {});
  EXPECT_TRUE(r.passed) << r.text();
  EXPECT_LT(Figure(r, "hold1_rms_mm"), 5.0) << r.text();
  EXPECT_LT(Figure(r, "hold2_rms_mm"), 5.0) << r.text();
  EXPECT_LT(Figure(r, "estimate_position_rms_mm"), 1.0) << r.text();
}

net::FaultSettings BadNetwork() {
  net::FaultSettings network;
  network.loss = 0.1;
  network.jitter = 0.005;
  return network;
}

TEST(DistributedLoop, LiftDropMeetsItsFiguresThroughLossAndJitter) {
  const ScenarioResult r = RunDistributed("lift-drop", BadNetwork());
  EXPECT_TRUE(r.passed) << r.text();
  EXPECT_TRUE(r.figures["never_dropped"].get<bool>()) << r.text();
  EXPECT_LT(Figure(r, "hold1_rms_mm"), 5.0) << r.text();
  EXPECT_LT(Figure(r, "hold2_rms_mm"), 5.0) << r.text();
}

TEST(DistributedLoop, TrackFollowsThroughLossAndJitter) {
  const ScenarioResult r = RunDistributed("track", BadNetwork());
  EXPECT_TRUE(r.passed) << r.text();
  EXPECT_LT(Figure(r, "error_rms_mm"), 5.0) << r.text();
}

}  // namespace
}  // namespace dexmpc
