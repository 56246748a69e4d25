// The parts of the Python module dexmpc (dexmpc_module.cc puts them together) and what they share:
// numpy conversions and interrupting long C++ runs from Python.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace dexmpc::python {

namespace py = pybind11;

void BindTask(py::module_& m);       // Task
void BindPlanner(py::module_& m);    // Planner
void BindLoops(py::module_& m);      // run_experiment, run_loop, Loop
void BindLogLoading(py::module_& m); // load_log

// A new float64 array of `shape` with a copy of `data` (row-major).
py::array_t<double> ToArray(const double* data, const std::vector<py::ssize_t>& shape);

// The values of `values` (any sequence or array, any shape, as float64), flattened; throws
// ValueError naming `what` unless there are `size` of them.
std::vector<double> ToValues(const py::handle& values, size_t size, const std::string& what);

// A path given as str or os.PathLike (pathlib.Path), as a string.
std::string PathString(const py::handle& path);

// Called without the GIL during a long run: takes the GIL and throws py::error_already_set when a
// signal handler raised (Ctrl-C: KeyboardInterrupt).
void ThrowOnPendingSignal();

}  // namespace dexmpc::python
