// The plant a command runs against, from its options.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "dexmpc/experiments/plant.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

struct PlantOptions {
  std::string plant = "planning";  // "planning": the planning model as its own world
  std::string world;               // world model file (default: the task's)
  unsigned seed = 1;               // seeds every random source of the simulated world
};

void AddPlantOptions(CLI::App* cmd, PlantOptions* options);
std::unique_ptr<Plant> MakePlant(const Task& task, const PlantOptions& options);

}  // namespace dexmpc
