#include "python/run_options.h"

namespace dexmpc::python {
namespace {

template <typename T>
T Cast(const py::handle& value, const char* name) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(name) + ": cannot take " + std::string(py::repr(value)));
  }
}

bool InPython(const RunOption& r) { return !(r.group & kCommandLineOptions); }

// A Python value as the row's kind takes it: a number, a bool, a text (None: "" for a file).
RunOptionValue ValueOf(const RunOption& r, const py::handle& v) {
  switch (r.kind) {
    case RunOptionKind::kNumber:
    case RunOptionKind::kInteger:
      if (py::isinstance<py::bool_>(v)) throw py::type_error(std::string(r.name) + ": cannot take " + std::string(py::repr(v)));
      return Cast<double>(v, r.name);
    case RunOptionKind::kFlag:
      if (!py::isinstance<py::bool_>(v)) throw py::type_error(std::string(r.name) + ": cannot take " + std::string(py::repr(v)));
      return Cast<bool>(v, r.name);
    case RunOptionKind::kText:
      return v.is_none() ? std::string() : Cast<std::string>(v, r.name);
    case RunOptionKind::kChoice:
      break;
  }
  return Cast<std::string>(v, r.name);
}

void Set(const RunOption& r, const py::handle& value, RunOptions* o) {
  const RunOptionValue v = ValueOf(r, value);
  try {
    dexmpc::SetRunOption(r, v, o);
  } catch (const RunOptionError& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace

void ReadRunOptions(const py::kwargs& kwargs, RunOptions* o) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = Cast<std::string>(key, "option");
    const RunOption* row = FindRunOption(name);
    if (!row || !InPython(*row)) throw py::type_error("unknown option '" + name + "' (the options: help(dexmpc.run_loop))");
    Set(*row, value, o);
  }
}

void SetRunOption(const char* name, const py::handle& value, RunOptions* o) { Set(*FindRunOption(name), value, o); }

std::string RunOptionsDoc() {
  const RunOptions defaults;  // the functions' (lockstep)
  std::string doc;
  for (const RunOption& r : RunOptionTable()) {
    if (InPython(r)) doc += std::string("  ") + r.name + ": " + RunOptionHelp(r, defaults) + "\n";
  }
  return doc;
}

}  // namespace dexmpc::python
