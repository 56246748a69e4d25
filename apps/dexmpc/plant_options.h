// The command line's options of the plant a command runs against (PlantOptions,
// experiments/plant_factory.h, which makes the plant from them).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dexmpc/experiments/plant_factory.h"

namespace dexmpc {

void AddPlantOptions(CLI::App* cmd, PlantOptions* options);
// The simulated world's options alone (object, cameras, hidden errors, seed, world file) and the
// controller's (PD, feedforward, estimator, calibration, collider): the processes' commands.
void AddWorldOptions(CLI::App* cmd, PlantOptions* options);
void AddControllerOptions(CLI::App* cmd, PlantOptions* options);
// Those two groups' values as command-line arguments (`launch` passes them to every process).
std::vector<std::string> ProcessArguments(const PlantOptions& options);
// Adds --calibration alone (commands without a plant).
void AddCalibrationOption(CLI::App* cmd, PlantOptions* options);

}  // namespace dexmpc
