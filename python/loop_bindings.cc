// dexmpc.run_experiment and dexmpc.run_loop: the closed loop of `dexmpc experiment` and
// `dexmpc run` (the same plant, agent and log), in lockstep, with the GIL released while it runs;
// run_loop takes it back only to call the Python script (dexmpc.Loop: the running loop).
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "dexmpc/core/state.h"
#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/experiment_run.h"
#include "dexmpc/experiments/scenario.h"
#include "python/bindings.h"
#include "python/run_options.h"

namespace dexmpc::python {
namespace {

// Control periods between checks for Ctrl-C in a run without a Python script.
constexpr int kSignalCheckPeriods = 200;

RunOptions ReadOptions(unsigned seed, const std::string& hidden_errors, const py::kwargs& kwargs) {
  RunOptions o;
  o.plant.seed = seed;
  SetRunOption("hidden_errors", py::str(hidden_errors), &o);
  ReadRunOptions(kwargs, &o);
  return o;
}

py::object FromJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// What the script sees of the running loop; nothing once the run is over.
class LoopView {
 public:
  explicit LoopView(const Task& task) : task_(task) {
    if (const ModelObject* object = task.platform.object()) object_qpos_ = object->qpos_adr;
  }
  void Attach(ClosedLoop* loop) { loop_ = loop; }

  double time() { return Loop().plant()->time(); }
  py::array_t<double> target() { return ToArray(Loop().target(), {3}); }
  py::array_t<double> target_velocity() { return ToArray(Loop().target_velocity(), {3}); }
  void set_target(const py::handle& pos, const py::handle& velocity) {
    const auto finite = [](const std::vector<double>& v, const std::string& what) {
      if (!std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); })) {
        throw py::value_error(what + ": expected finite numbers");
      }
      return v;
    };
    const std::vector<double> p = finite(ToValues(pos, 3, "target"), "target");
    if (velocity.is_none()) {
      Loop().SetTarget(p.data());
    } else {
      const std::vector<double> v = finite(ToValues(velocity, 3, "velocity"), "velocity");
      Loop().SetTarget(p.data(), v.data());
    }
  }
  double target_yaw() { return Loop().target_yaw(); }
  double target_yaw_rate() { return Loop().target_yaw_rate(); }
  void set_target_yaw(double yaw, double rate) {
    if (!std::isfinite(yaw) || !std::isfinite(rate)) throw py::value_error("target yaw: expected finite numbers");
    Loop().SetTargetYaw(yaw, rate);
  }
  void event(const std::string& text) { Loop().Event(text); }
  int plans() { return static_cast<int>(Loop().updates().size()); }

  py::dict estimate() {
    const PlannerState& s = Loop().state();
    const mjModel* m = task_.model.get();
    py::dict d;
    d["time"] = s.time;
    d["qpos"] = ToArray(s.state.data(), {m->nq});
    d["qvel"] = ToArray(s.state.data() + m->nq, {m->nv});
    d["state"] = ToArray(s.state.data(), {StateDim(m)});
    if (object_qpos_ >= 0) {
      d["object_pos"] = ToArray(s.state.data() + object_qpos_, {3});
      d["object_quat"] = ToArray(s.state.data() + object_qpos_ + 3, {4});
    }
    d["object_mass"] = Loop().identified_object().mass;
    d["object_radius_change"] = Loop().identified_object().radius_change;
    return d;
  }

  py::object truth() {
    SimulationAccess* sim = Loop().plant()->simulation();
    if (!sim) return py::none();
    const WorldTruth t = sim->Truth();
    py::dict d;
    if (t.has_object) {
      d["object_pos"] = ToArray(t.object_pos, {3});
      d["object_quat"] = ToArray(t.object_quat, {4});
    }
    std::vector<double> tips;
    for (const auto& tip : t.tips) tips.insert(tips.end(), tip.begin(), tip.end());
    d["tips"] = ToArray(tips.data(), {static_cast<py::ssize_t>(t.tips.size()), 3});
    return d;
  }

 private:
  ClosedLoop& Loop() {
    if (!loop_) throw py::value_error("dexmpc.Loop: the run is over");
    return *loop_;
  }

  const Task& task_;
  int object_qpos_ = -1;
  ClosedLoop* loop_ = nullptr;
};

// The loop's in-memory samples (one per 10 ms) as arrays, with the run's counts.
py::dict RunResult(const ClosedLoop& loop, const std::string& log) {
  const std::vector<RunSample>& samples = loop.samples();
  const py::ssize_t n = static_cast<py::ssize_t>(samples.size());
  std::vector<double> time, target, object, object_quat, estimate, plan_z;
  for (const RunSample& s : samples) {
    time.push_back(s.time);
    target.insert(target.end(), s.target, s.target + 3);
    object.insert(object.end(), s.truth.object_pos, s.truth.object_pos + 3);
    object_quat.insert(object_quat.end(), s.truth.object_quat, s.truth.object_quat + 4);
    estimate.insert(estimate.end(), s.est_pos, s.est_pos + 3);
    plan_z.push_back(s.plan_object_z);
  }
  py::dict samples_dict;
  samples_dict["time"] = ToArray(time.data(), {n});
  samples_dict["target"] = ToArray(target.data(), {n, 3});
  samples_dict["object"] = ToArray(object.data(), {n, 3});
  samples_dict["object_quat"] = ToArray(object_quat.data(), {n, 4});
  samples_dict["estimate"] = ToArray(estimate.data(), {n, 3});
  samples_dict["plan_object_z"] = ToArray(plan_z.data(), {n});
  py::dict d;
  d["plans"] = loop.updates().size();
  d["samples"] = samples_dict;
  d["log"] = log.empty() ? py::object(py::none()) : py::object(py::str(log));
  return d;
}

std::string TaskPath(const py::handle& task) {
  if (py::isinstance<Task>(task)) return task.cast<const Task&>().path;
  return PathString(task);
}

// A log directory, or "" for none.
std::string LogDir(const py::handle& log) { return log.is_none() ? "" : PathString(log); }

py::object RunExperiment(const std::string& name, unsigned seed, const py::object& log_arg,
                         const std::string& hidden_errors, const py::object& task_arg, const py::kwargs& kwargs) {
  const RunOptions o = ReadOptions(seed, hidden_errors, kwargs);
  ExperimentRunSettings run;
  run.task = task_arg.is_none() ? "" : TaskPath(task_arg);
  run.plant = o.plant;
  run.loop = o.loop;
  run.log = LogDir(log_arg);
  std::string summary;
  {
    py::gil_scoped_release release;
    std::unique_ptr<Scenario> scenario = MakeScenario(name);
    int periods = 0;
    const ExperimentRunResult r = RunExperiment(*scenario, run, [&](double) {
      if (++periods % kSignalCheckPeriods == 0) ThrowOnPendingSignal();
    });
    summary = r.result.figures.dump();
  }
  return FromJson(summary);
}

py::dict RunLoop(const py::object& task_arg, double duration, const py::object& callback, unsigned seed,
                 const py::object& log_arg, const std::string& hidden_errors, const py::kwargs& kwargs) {
  if (!(duration > 0)) throw py::value_error("duration: expected a positive number of seconds");
  if (!callback.is_none() && !PyCallable_Check(callback.ptr())) throw py::type_error("callback: not callable");
  const RunOptions o = ReadOptions(seed, hidden_errors, kwargs);
  const std::string task_path = TaskPath(task_arg), log = LogDir(log_arg);
  std::unique_ptr<Task> task;
  LoopAgent agent;
  std::unique_ptr<Plant> plant;
  {
    py::gil_scoped_release release;
    task = std::make_unique<Task>(LoadCalibratedTask(task_path, o.plant));
    agent = MakeLoopAgent(*task, o.loop);
    plant = MakePlant(*task, o.plant);
  }
  ClosedLoopSettings settings;
  settings.duration = duration;
  settings.log_dir = log;
  ClosedLoop loop(*task, plant.get(), agent.agent.get(), settings);
  auto view = std::make_shared<LoopView>(*task);
  const py::object view_object = py::cast(view);
  view->Attach(&loop);
  const bool has_callback = !callback.is_none();
  int periods = 0;
  Script script = [&](double t, ClosedLoop&) {
    if (!has_callback) {
      if (++periods % kSignalCheckPeriods == 0) ThrowOnPendingSignal();
      return;
    }
    py::gil_scoped_acquire acquire;
    callback(t, view_object);
  };
  try {
    py::gil_scoped_release release;
    loop.Run(script);
    if (loop.log()) loop.log()->Close();
  } catch (...) {
    view->Attach(nullptr);
    throw;
  }
  view->Attach(nullptr);
  return RunResult(loop, settings.log_dir);
}

}  // namespace

void BindLoops(py::module_& m) {
  const std::string options = RunOptionsDoc();
  py::class_<LoopView, std::shared_ptr<LoopView>>(m, "Loop", R"(The running closed loop, as run_loop's callback sees it.

Valid while run_loop runs; afterwards every member raises ValueError.)")
      .def_property_readonly("time", &LoopView::time, "simulated time (s)")
      .def_property_readonly("target", &LoopView::target, "the target position of the object (m)")
      .def_property_readonly("target_velocity", &LoopView::target_velocity,
                             "the target's velocity the planner moves it along (m/s; zero: it stands still)")
      .def("set_target", &LoopView::set_target, py::arg("pos"), py::arg("velocity") = py::none(),
           "Moves the target (x, y, z in m): the planner's from this control period on, the world's display. "
           "velocity (m/s), for a target on a known path: the planner moves the target along it over its "
           "horizon; None: the target stands still.")
      .def_property_readonly("target_yaw", &LoopView::target_yaw,
                             "the target's yaw about the vertical, from the task's target orientation (rad)")
      .def_property_readonly("target_yaw_rate", &LoopView::target_yaw_rate,
                             "the rate the planner turns the target at over its horizon (rad/s)")
      .def("set_target_yaw", &LoopView::set_target_yaw, py::arg("yaw"), py::arg("rate") = 0.0,
           "Turns the target about the vertical to yaw (rad, from the task's target orientation): the "
           "planner's from this control period on, the world's display. rate (rad/s), for a target that "
           "turns on a known schedule: the planner turns it at that rate over its horizon.")
      .def("event", &LoopView::event, py::arg("text"), "Logs an event at this time (events.csv).")
      .def_property_readonly("plans", &LoopView::plans, "plans published so far")
      .def_property_readonly("estimate", &LoopView::estimate,
                             "the state the planner was last given (dict: time, qpos, qvel, state, object_pos, "
                             "object_quat, object_mass, object_radius_change: NaN until identified); the model's defaults before "
                             "the first control period")
      .def_property_readonly("truth", &LoopView::truth,
                             "the simulated world's truth (dict: object_pos, object_quat, tips), never the "
                             "planner's; None without a simulation");

  m.def("run_experiment", &RunExperiment, py::arg("name"), py::arg("seed") = 1, py::arg("log") = py::none(),
        py::arg("hidden_errors") = "default", py::kw_only(),
        py::arg("task") = py::none(),
        (R"(Runs an experiment as `dexmpc experiment NAME --no-report` does, in lockstep, and returns
its summary (the figures the command prints, as a dict; summary.json of the log).

name: lift-drop, track, move-bases, push, or an experiment file (docs/experiment-format.md).
seed: the simulated world's random sources.
log: a log directory to write (docs/log-format.md), or None. hidden_errors: 'default' (drawn
from the seed; without a calibration a warning on stderr) or 'none'. task: a task file or a
dexmpc.Task (default: the experiment's, else models/phantom_lift/task.xml). The other options,
by keyword:
)" + options)
            .c_str());
  m.def("run_loop", &RunLoop, py::arg("task"), py::arg("duration"), py::arg("callback") = py::none(),
        py::kw_only(), py::arg("seed") = 1, py::arg("log") = py::none(), py::arg("hidden_errors") = "default",
        (R"(Runs the closed loop of `dexmpc run TASK` in lockstep for `duration` simulated seconds,
calling callback(time, loop) every control period before the world steps (loop: a dexmpc.Loop,
to read and move the target, read the estimate, log events). Returns a dict: plans (the number
published), log, and samples (one per 10 ms: time, target, object, object_quat (world truth),
estimate (the estimated object position), plan_object_z, numpy arrays).

task: a task file or a dexmpc.Task (its path: the calibration in force is applied). seed, log,
hidden_errors: as in run_experiment. An exception in the callback ends the run and propagates.
The other options, by keyword:
)" + options)
            .c_str());
}

}  // namespace dexmpc::python
