#include "bench/lift_replay.h"

#include "dexmpc/agent/agent.h"
#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/robot_plant.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/planners/state_recording.h"

namespace dexmpc {

void RecordLiftStates(const Task& task, const std::string& path) {
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 1);
  RecordingPlanner recorder(&planner);
  Agent agent(&recorder, AgentSettings{});
  RobotPlant plant(task, task.world_path, ExactlyCalibratedRobot());  // seed 1, estimated state
  std::unique_ptr<Scenario> scenario = MakeScenario("lift-drop");
  ClosedLoopSettings settings;
  settings.duration = scenario->duration();
  ClosedLoop loop(task, &plant, &agent, settings);
  loop.Run([&](double t, ClosedLoop& l) { scenario->Script(t, l); });
  WritePlannerStates(path, "planner states of a lockstep lift-drop on the world model (seed 1, 20 ms latency)",
                     recorder.states());
}

}  // namespace dexmpc
