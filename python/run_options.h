// The keyword options of run_experiment and run_loop: the plant's and the agent's, named as the
// command line's options are (--pd-gain-scale: pd_gain_scale), in lockstep.
#pragma once

#include <string>

#include "dexmpc/experiments/loop_agent.h"
#include "dexmpc/experiments/plant_factory.h"
#include "python/bindings.h"

namespace dexmpc::python {

struct RunOptions {
  PlantOptions plant;
  LoopOptions loop;  // mode lockstep
};

// Sets the options named in kwargs over the defaults of *options. Throws TypeError for a name
// that is not an option and ValueError for a value outside its choices (a plant, a state, ...).
void ReadRunOptions(const py::kwargs& kwargs, RunOptions* options);

// Every option with its default and meaning, for the functions' docstrings.
std::string RunOptionsDoc();

}  // namespace dexmpc::python
