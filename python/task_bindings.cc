// dexmpc.Task: a task file loaded as the planner sees it (LoadTask; no kinematic calibration: the
// run functions apply the one in force themselves).
#include <memory>
#include <string>
#include <vector>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/state.h"
#include "dexmpc/planners/ilqg/settings.h"
#include "dexmpc/task/task.h"
#include "python/bindings.h"

namespace dexmpc::python {

void BindTask(py::module_& m) {
  py::class_<Task, std::shared_ptr<Task>>(m, "Task", R"(A task file: the planning model, the cost written in it and the world it names.

Task(path) loads it as `dexmpc plan` does (no kinematic calibration); InputError names the file
and the problem when it does not load. States are qpos, qvel, act (nx = nq + nv + na values);
the plan's gains act on tangent-space differences (ndx = 2 nv + na).)")
      .def(py::init([](const py::object& path) { return std::make_shared<Task>(LoadTask(PathString(path))); }),
           py::arg("path"))
      .def_readonly("path", &Task::path, "the task file")
      .def_readonly("world_path", &Task::world_path, "the world model file the task names (task:world)")
      .def_property_readonly("nq", [](const Task& t) { return t.model->nq; })
      .def_property_readonly("nv", [](const Task& t) { return t.model->nv; })
      .def_property_readonly("na", [](const Task& t) { return t.model->na; })
      .def_property_readonly("nu", [](const Task& t) { return t.model->nu; }, "controls (actuators)")
      .def_property_readonly("nmocap", [](const Task& t) { return t.model->nmocap; }, "mocap bodies (target, bases)")
      .def_property_readonly("nx", [](const Task& t) { return StateDim(t.model.get()); }, "state size: nq + nv + na")
      .def_property_readonly("ndx", [](const Task& t) { return TangentDim(t.model.get()); },
                             "tangent-space state size: 2 nv + na")
      .def_property_readonly(
          "horizon", [](const Task& t) { return ReadIlqgSettings(t.model.get(), t.path).horizon; },
          "the plan's knots N (planner:horizon)")
      .def_property_readonly(
          "timestep",
          [](const Task& t) {
            const double dt = ReadIlqgSettings(t.model.get(), t.path).timestep;
            return dt > 0 ? dt : t.model->opt.timestep;
          },
          "the planning step in seconds (planner:timestep, else the model's)")
      .def_property_readonly(
          "cost_terms",
          [](const Task& t) {
            std::vector<std::string> names;
            for (const CostTerm& term : t.cost.terms()) names.push_back(term.name);
            return names;
          },
          "the names of the cost terms, in order (the logs' cost_<name> columns)")
      .def(
          "initial_state",
          [](const Task& t) {
            std::vector<double> x(StateDim(t.model.get()));
            t.InitialState(x.data());
            return ToArray(x.data(), {static_cast<py::ssize_t>(x.size())});
          },
          "The initial state (nx values): the keyframe task:keyframe names, else the first, else qpos0 at rest.")
      .def(
          "qpos_index",
          [](const Task& t, const std::string& joint) {
            return t.model->jnt_qposadr[RequireId(t.model.get(), mjOBJ_JOINT, joint, t.path)];
          },
          py::arg("joint"),
          "The index in qpos (and in a state) of a joint's first coordinate; the free joint \"object\" has x, y, z, "
          "qw, qx, qy, qz from there.")
      .def(
          "mocap_index",
          [](const Task& t, const std::string& body) {
            const int id = t.model->body_mocapid[RequireId(t.model.get(), mjOBJ_BODY, body, t.path)];
            if (id < 0) throw InputError(t.path, body, "is not a mocap body");
            return id;
          },
          py::arg("body"),
          "The row of a mocap body (the target \"target\", a base \"arm0_base\") in set_state's mocap_pos, mocap_quat "
          "and mocap_vel.")
      .def("__repr__", [](const Task& t) { return "dexmpc.Task('" + t.path + "')"; });
}

}  // namespace dexmpc::python
