// The Python module dexmpc: the task, the planner, the closed loops and the logs of dexmpc, with
// numpy arrays. Built by CMake into build/<type>/python (PYTHONPATH=build/release/python).
#include <algorithm>

#include "dexmpc/core/data_directory.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "python/bindings.h"

namespace dexmpc::python {

py::array_t<double> ToArray(const double* data, const std::vector<py::ssize_t>& shape) {
  py::array_t<double> array(shape);
  std::copy(data, data + array.size(), array.mutable_data());
  return array;
}

std::vector<double> ToValues(const py::handle& values, size_t size, const std::string& what) {
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!array) {
    PyErr_Clear();
    throw py::type_error(what + ": expected numbers, got " + std::string(py::str(py::type::of(values))));
  }
  if (static_cast<size_t>(array.size()) != size) {
    throw py::value_error(what + ": expected " + std::to_string(size) + " values, got " + std::to_string(array.size()));
  }
  return std::vector<double>(array.data(), array.data() + size);
}

std::string PathString(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}

void ThrowOnPendingSignal() {
  py::gil_scoped_acquire acquire;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

}  // namespace dexmpc::python

PYBIND11_MODULE(dexmpc, m) {
  namespace py = pybind11;
  using namespace dexmpc::python;
  m.doc() = R"(dexmpc: receding-horizon iLQG control of dexterous manipulation on MuJoCo.

Task(path)                      a task file: the planning model and its cost
Planner(task, threads, horizon) iLQG on a task: set_state, iterate, the plan as numpy arrays
run_experiment(name, ...)       one of the paper's experiments, lockstep: its summary
run_loop(task, duration, callback, ...)
                                the closed loop on the simulated world, lockstep, calling
                                callback(time, loop) every control period
load_log(directory)             a log directory's CSV files as numpy arrays, and its summary
data_directory()                where models/, configs/ and sweeps/ are read from (an installed
                                module: P/share/dexmpc)

Errors in input (files, tasks, logs) raise dexmpc.InputError (a ValueError) whose message reads
"FILE: ELEMENT: PROBLEM"; runs release the GIL, and Ctrl-C interrupts them.)";
  // MuJoCo's fatal errors as exceptions, not exits, before anything loads a model
  dexmpc::InstallErrorHandler();
  py::register_exception<dexmpc::InputError>(m, "InputError", PyExc_ValueError);
  BindTask(m);
  BindPlanner(m);
  BindLoops(m);
  BindLogLoading(m);
  m.def("data_directory", [] { return dexmpc::DataDirectory(); },
        "The folder models/, configs/ and sweeps/ are read from: $DEXMPC_DATA_DIR, else an installed "
        "module's P/share/dexmpc, else the source tree it was built from.");
}
