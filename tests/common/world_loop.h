// An experiment on a plant (the world model through the robot plant, by default), for the
// closed-loop tests: the scenario's script and summary, the task's planner on two threads,
// lockstep at 20 ms latency.
#pragma once

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/experiments/robot_plant.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {

inline ScenarioResult RunScenario(const Task& task, const std::string& name, Plant* plant,
                                  double latency = AgentSettings{}.latency) {
  std::unique_ptr<Scenario> scenario = MakeScenario(name);
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 2);
  AgentSettings agent_settings;
  agent_settings.latency = latency;
  Agent agent(&planner, agent_settings);
  ClosedLoopSettings settings;
  settings.duration = scenario->duration();
  ClosedLoop loop(task, plant, &agent, settings);
  loop.Run([&](double t, ClosedLoop& l) { scenario->Script(t, l); });
  return scenario->Summarize(loop);
}

inline ScenarioResult RunScenarioOnWorld(const Task& task, const std::string& name,
                                         const RobotPlantSettings& plant_settings,
                                         double latency = AgentSettings{}.latency) {
  RobotPlant plant(task, task.world_path, plant_settings);
  return RunScenario(task, name, &plant, latency);
}

// A number of the summary's figures (NaN for null); fails the test when the key is missing.
inline double Figure(const ScenarioResult& r, const std::string& key) {
  if (!r.figures.contains(key)) {
    ADD_FAILURE() << key << " missing from " << r.text();
    return NAN;
  }
  return r.figures[key].is_number() ? r.figures[key].get<double>() : NAN;
}

}  // namespace dexmpc
