// The command line's run options (experiments/run_options.h: the plant's, the world's, the
// controller's, the planner's and the loop's), bound to CLI11 from the one table: each row
// becomes --name-with-dashes with its help, unit and range, and a value outside the range is
// refused with the table's words.
#pragma once

#include <initializer_list>

#include <CLI/CLI.hpp>

#include "dexmpc/experiments/run_options.h"

namespace dexmpc {

// Adds every row of `groups` (RunOptionGroup bits), in the table's order, setting *options.
void AddRunOptions(CLI::App* cmd, unsigned groups, RunOptions* options);
// Adds the rows named (snake_case, as in the table) alone.
void AddRunOptions(CLI::App* cmd, std::initializer_list<const char*> names, RunOptions* options);

}  // namespace dexmpc
