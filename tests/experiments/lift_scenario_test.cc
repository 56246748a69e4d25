// The lift on the planning model as its own world, in lockstep: the closed loop without the robot layer.
#include <numbers>

#include <gtest/gtest.h>

#include "dexmpc/experiments/metrics.h"
#include "../common/planning_loop.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

std::vector<RunSample> RunLift(const Task& task, double duration) {
  return RunOnPlanningModel(task, duration, 2).samples;  // lockstep, 20 ms latency
}

TEST(LiftScenario, LiftsWithinThreeSecondsAndHoldsUpright) {
  const Task task = LoadTask(kLift);
  const std::vector<RunSample> samples = RunLift(task, 8.0);
  // the target is 5 cm above the object's resting height
  EXPECT_NEAR(samples.front().target[2] - samples.front().truth.object_pos[2], 0.05, 1e-9);
  const double settle = SettleTime(samples, 0.0, 0.01, 5.0);
  ASSERT_FALSE(std::isnan(settle)) << "never held within 1 cm for 5 s";
  EXPECT_LE(settle, 3.0);
  double rms, max_error, tilt_rms, max_tilt;
  WindowStats(samples, settle, settle + 5.0, HeightError, &rms, &max_error);
  WindowStats(samples, settle, settle + 5.0, Tilt, &tilt_rms, &max_tilt);
  EXPECT_LT(max_error, 0.01);
  EXPECT_LT(max_tilt, 10.0 * std::numbers::pi / 180.0);
  RecordProperty("settle_s", std::to_string(settle));
  RecordProperty("hold_rms_mm", std::to_string(rms * 1e3));
}

TEST(LiftScenario, RepeatsToTheBit) {
  const Task task = LoadTask(kLift);
  const std::vector<RunSample> a = RunLift(task, 1.0);
  const std::vector<RunSample> b = RunLift(task, 1.0);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a[i].truth.object_pos[k], b[i].truth.object_pos[k]) << i;
    for (int t = 0; t < 4; ++t) {
      for (int k = 0; k < 3; ++k) ASSERT_EQ(a[i].truth.tips[t][k], b[i].truth.tips[t][k]) << i;
    }
  }
}

}  // namespace
}  // namespace dexmpc
