#include "apps/dexmpc/plant_factory.h"

#include "dexmpc/experiments/torque_plant.h"

namespace dexmpc {

void AddPlantOptions(CLI::App* cmd, PlantOptions* o) {
  cmd->add_option("--plant", o->plant, "planning: the planning model is the world")
      ->check(CLI::IsMember({"planning"}));
  cmd->add_option("--world", o->world, "world model (default: the task's task:world)");
  cmd->add_option("--seed", o->seed, "seed of the simulated world's random sources");
}

std::unique_ptr<Plant> MakePlant(const Task& task, const PlantOptions& o) {
  (void)o;
  return std::make_unique<TorquePlant>(task);
}

}  // namespace dexmpc
