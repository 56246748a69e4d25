// The recorded lift that the benchmarks replay, so that they time iterations the way the agent
// runs them: each from the next state of a real lift, warm-started from the plan of the one
// before.
//
// bench/reference/lift_states.csv (format: planners/state_recording.h) is a lockstep `lift-drop`
// on the world model with `dexmpc experiment`'s defaults (estimated state, noise seed 1, 20 ms
// latency) on a robot without hidden kinematic errors (ExactlyCalibratedRobot): one row per
// planner update, every 20 ms of the 12 s script. Tests read it too, as a set of real grasp
// states.
#pragma once

#include <string>

#include "dexmpc/task/task.h"

namespace dexmpc {

// Runs that lift-drop on the task's world and writes the planner's states to path.
void RecordLiftStates(const Task& task, const std::string& path);

}  // namespace dexmpc
