// The keyword options of run_experiment and run_loop, read through the run options' table
// (experiments/run_options.h): each keyword is a row's name (--pd-gain-scale: pd_gain_scale),
// with the row's range or choices. The runs are lockstep: the mode and the video are the
// command line's alone.
#pragma once

#include <string>

#include "dexmpc/experiments/run_options.h"
#include "python/bindings.h"

namespace dexmpc::python {

// Sets the options named in kwargs over the defaults of *options. Throws TypeError for a name
// that is not an option or a value of the wrong type, and ValueError (with the table's words) for
// a value outside its range or choices.
void ReadRunOptions(const py::kwargs& kwargs, RunOptions* options);
// Sets one option by its row's name (the runs' own arguments: seed, hidden_errors).
void SetRunOption(const char* name, const py::handle& value, RunOptions* options);

// Every option with its meaning, unit and range, for the functions' docstrings.
std::string RunOptionsDoc();

}  // namespace dexmpc::python
