// The subcommands of the dexmpc program; each is defined in command_<name>.cc.
#pragma once

#include <CLI/CLI.hpp>

namespace dexmpc {

void AddInfoCommand(CLI::App& app);
void AddPlanCommand(CLI::App& app);
void AddRunCommand(CLI::App& app);
void AddExperimentCommand(CLI::App& app);
void AddReportCommand(CLI::App& app);
void AddViewCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);
void AddSweepCommand(CLI::App& app);
// world, robotd, mocapd, hub, control, launch (command_processes.cc)
void AddProcessCommands(CLI::App& app);

}  // namespace dexmpc
