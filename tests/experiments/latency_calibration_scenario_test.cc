// The mocap delay set in the simulated world is found from a closed-loop run's log.
#include <filesystem>

#include <gtest/gtest.h>

#include "dexmpc/calibration/latency_calibration.h"
#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/robot_plant.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {
namespace {

double FoundLatency(double latency) {
  const Task task = LoadTask(std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml");
  const std::string log = (std::filesystem::temp_directory_path() /
                           ("dexmpc_latency_" + std::to_string(static_cast<int>(latency * 1e3)) + ".csv"))
                              .string();
  {
    IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 2);
    Agent agent(&planner, AgentSettings{});
    RobotPlantSettings settings = ExactlyCalibratedRobot();
    settings.mocap.latency = latency;
    settings.latency_log = log;
    RobotPlant plant(task, task.world_path, settings);
    ClosedLoopSettings loop_settings;
    loop_settings.duration = 6.0;
    ClosedLoop loop(task, &plant, &agent, loop_settings);
    loop.Run(nullptr);
  }  // the plant writes the log
  const LatencyCalibration c = CalibrateLatency(ReadLatencyLog(log));
  EXPECT_TRUE(c.estimate.ok());
  return c.estimate.delay;
}

TEST(LatencyCalibrationScenario, FindsTheWorldsMocapDelay) {
  for (double latency : {0.005, 0.011, 0.020}) {
    EXPECT_NEAR(FoundLatency(latency), latency, 0.001) << "set " << latency;
  }
}

}  // namespace
}  // namespace dexmpc
