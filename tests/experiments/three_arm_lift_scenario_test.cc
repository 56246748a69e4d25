// The lift on a platform of three arms (models/phantom3_lift): nothing in the loop assumes the
// paper's four. The world model through three simulated Phantoms and their PD controllers, the
// estimator on their encoders and the motion capture, lockstep at 20 ms planner latency.
#include <string>

#include <gtest/gtest.h>

#include "../common/world_loop.h"
#include "dexmpc/core/platform.h"

namespace dexmpc {
namespace {

const std::string kThreeArmLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom3_lift/task.xml";

TEST(ThreeArmLift, LiftsAndHoldsTheObjectBothTimes) {
  const Task task = LoadTask(kThreeArmLift);
  ASSERT_EQ(task.platform.num_arms(), 3);
  ASSERT_EQ(task.model->nu, 9);
  const ScenarioResult r = RunScenarioOnWorld(task, "lift-drop", ExactlyCalibratedRobot());
  EXPECT_TRUE(r.passed) << r.text();  // never dropped, held within 5 mm RMS both times
  EXPECT_LT(Figure(r, "estimate_position_rms_mm"), 1.5) << r.text();
}

}  // namespace
}  // namespace dexmpc
