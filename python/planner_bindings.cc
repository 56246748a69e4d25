// dexmpc.Planner: iLQG on a task, from states Python gives it; the plan as numpy arrays. The same
// planner, settings and state as `dexmpc plan` give the same plan to the bit.
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "dexmpc/core/state.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "python/bindings.h"

namespace dexmpc::python {
namespace {

// The names are planner.csv's (docs/log-format.md), plus the warm start's cost, whether the
// iteration improved the plan and the knots its kept gains were shifted by.
py::dict ReportDict(const IterationReport& r) {
  py::dict d;
  d["warm_start_cost"] = r.warm_start_cost;
  d["cost"] = r.cost;
  d["alpha"] = r.alpha;
  d["regularization"] = r.regularization;
  d["line_search_rollouts"] = r.line_search_rollouts;
  d["improved"] = r.improved;
  d["gains_shift"] = r.gains_shift;
  d["rollout_ms"] = r.times.rollout;
  d["derivatives_ms"] = r.times.derivatives;
  d["backward_ms"] = r.times.backward;
  d["forward_ms"] = r.times.forward;
  d["total_ms"] = r.times.total;
  return d;
}

class PythonPlanner {
 public:
  PythonPlanner(std::shared_ptr<Task> task, int threads, std::optional<int> horizon) : task_(std::move(task)) {
    if (threads < 1) throw py::value_error("threads: expected 1 or more, got " + std::to_string(threads));
    IlqgSettings settings = ReadIlqgSettings(task_->model.get(), task_->path);
    if (horizon) {
      if (*horizon < 1) throw py::value_error("horizon: expected 1 or more knots, got " + std::to_string(*horizon));
      settings.horizon = *horizon;
    }
    planner_ = std::make_unique<IlqgPlanner>(*task_, settings, threads);
    defaults_.Allocate(task_->model.get());
    planner_->AllocatePolicy(&policy_);
  }

  void SetState(const py::handle& x, double time, const py::object& mocap_pos, const py::object& mocap_quat,
                const py::object& mocap_vel) {
    PlannerState state = Defaults(time, mocap_pos, mocap_quat, mocap_vel);
    state.state = ToValues(x, state.state.size(), "state");
    Set(state);
  }

  void SetQposQvel(const py::handle& qpos, const py::handle& qvel, double time, const py::object& act,
                   const py::object& mocap_pos, const py::object& mocap_quat, const py::object& mocap_vel) {
    const mjModel* m = task_->model.get();
    PlannerState state = Defaults(time, mocap_pos, mocap_quat, mocap_vel);
    const std::vector<double> q = ToValues(qpos, m->nq, "qpos"), v = ToValues(qvel, m->nv, "qvel");
    std::copy(q.begin(), q.end(), state.state.begin());
    std::copy(v.begin(), v.end(), state.state.begin() + m->nq);
    if (!act.is_none()) {
      const std::vector<double> a = ToValues(act, m->na, "act");
      std::copy(a.begin(), a.end(), state.state.begin() + m->nq + m->nv);
    }
    Set(state);
  }

  void SetObject(double mass, double radius_change) {
    std::lock_guard<std::mutex> lock(mutex_);
    planner_->SetObjectParameters(ObjectParameters{.mass = mass, .radius_change = radius_change});
  }

  py::list Iterate(int n) {
    if (n < 1) throw py::value_error("n: expected 1 or more iterations, got " + std::to_string(n));
    if (!has_state_) throw py::value_error("Planner.iterate: no state yet (call set_state first)");
    std::vector<IterationReport> reports;
    {
      py::gil_scoped_release release;
      for (int i = 0; i < n; ++i) {
        if (i > 0) ThrowOnPendingSignal();  // takes the GIL: never while holding mutex_
        std::lock_guard<std::mutex> lock(mutex_);
        reports.push_back(planner_->Iterate());
        planner_->GetPolicy(&policy_);
      }
    }
    py::list out;
    for (const IterationReport& r : reports) out.append(ReportDict(r));
    return out;
  }

  void Reset() {
    std::lock_guard<std::mutex> lock(mutex_);
    planner_->Reset();
    planner_->AllocatePolicy(&policy_);  // no plan until the next iteration
  }

  // The plan's buffers, copied; ValueError before the first iteration.
  py::array_t<double> States() { return Copy(policy_.states(), {policy_.horizon() + 1, StateDim(model())}); }
  py::array_t<double> Controls() { return Copy(policy_.controls(), {policy_.horizon(), model()->nu}); }
  py::array_t<double> Gains() {
    return Copy(policy_.gains(), {policy_.horizon(), model()->nu, TangentDim(model())});
  }
  py::array_t<double> ContactForces() { return Copy(policy_.contact_forces(), {policy_.horizon(), model()->nv}); }
  py::array_t<double> KnotTimes() {
    std::lock_guard<std::mutex> lock(mutex_);
    RequirePlan();
    std::vector<double> t(policy_.horizon() + 1);
    for (size_t k = 0; k < t.size(); ++k) t[k] = policy_.start_time() + k * policy_.timestep();
    return ToArray(t.data(), {static_cast<py::ssize_t>(t.size())});
  }
  double Cost() {
    std::lock_guard<std::mutex> lock(mutex_);
    RequirePlan();
    return policy_.cost();
  }

  const std::shared_ptr<Task>& task() const { return task_; }
  int horizon() const { return planner_->settings().horizon; }
  double timestep() const { return planner_->model()->opt.timestep; }
  double object_mass() const { return planner_->object_mass(); }
  double object_radius_change() const { return planner_->object_radius_change(); }

 private:
  const mjModel* model() const { return planner_->model(); }

  PlannerState Defaults(double time, const py::object& mocap_pos, const py::object& mocap_quat,
                        const py::object& mocap_vel) const {
    PlannerState state;
    defaults_.CopyTo(&state);
    state.time = time;
    if (!mocap_pos.is_none()) state.mocap_pos = ToValues(mocap_pos, state.mocap_pos.size(), "mocap_pos");
    if (!mocap_quat.is_none()) state.mocap_quat = ToValues(mocap_quat, state.mocap_quat.size(), "mocap_quat");
    if (!mocap_vel.is_none()) state.mocap_vel = ToValues(mocap_vel, state.mocap_vel.size(), "mocap_vel");
    return state;
  }

  void Set(const PlannerState& state) {
    std::lock_guard<std::mutex> lock(mutex_);
    planner_->SetState(state);
    has_state_ = true;
  }

  void RequirePlan() const {
    if (policy_.empty()) throw py::value_error("Planner: no plan yet (call iterate first)");
  }

  py::array_t<double> Copy(const std::vector<double>& values, const std::vector<py::ssize_t>& shape) {
    std::lock_guard<std::mutex> lock(mutex_);
    RequirePlan();
    return ToArray(values.data(), shape);
  }

  std::shared_ptr<Task> task_;  // the planner borrows its cost
  std::unique_ptr<IlqgPlanner> planner_;
  PlannerState defaults_;  // the model's mocap poses, qpos0
  Policy policy_;          // the plan of the last iteration
  bool has_state_ = false;
  // iterate runs without the GIL; whoever holds mutex_ never waits for the GIL
  std::mutex mutex_;
};

}  // namespace

void BindPlanner(py::module_& m) {
  py::class_<PythonPlanner>(m, "Planner", R"(iLQG on a task (the planner `dexmpc plan` and the closed loops run).

Planner(task, threads=2, horizon=None): `threads` workers (the calling thread included), the
task's planner settings with `horizon` knots over them when given. set_state() gives the state to
plan from; each iterate() warm-starts from the last plan shifted to that state and takes one
iLQG step; the plan of the last iteration is in states, controls and gains.)")
      .def(py::init<std::shared_ptr<Task>, int, std::optional<int>>(), py::arg("task"), py::arg("threads") = 2,
           py::arg("horizon") = py::none())
      .def("set_state", &PythonPlanner::SetQposQvel, py::arg("qpos"), py::arg("qvel"), py::kw_only(),
           py::arg("time") = 0.0, py::arg("act") = py::none(), py::arg("mocap_pos") = py::none(),
           py::arg("mocap_quat") = py::none(), py::arg("mocap_vel") = py::none(),
           R"(The state to plan from: qpos (nq), qvel (nv) and act (na, default zeros), or one vector
of nx = nq + nv + na values. time: seconds. mocap_pos (nmocap x 3) and mocap_quat (nmocap x 4,
w first): the poses of the target and the arm bases, default the model's. mocap_vel (nmocap x
3, m/s): their velocities, along which the planner moves them over its horizon from time,
default zero (still).)")
      .def("set_state", &PythonPlanner::SetState, py::arg("state"), py::kw_only(), py::arg("time") = 0.0,
           py::arg("mocap_pos") = py::none(), py::arg("mocap_quat") = py::none(), py::arg("mocap_vel") = py::none())
      .def("set_object", &PythonPlanner::SetObject, py::kw_only(), py::arg("mass") = NAN, py::arg("radius_change") = NAN,
           R"(The held object as identified, to plan with from the next iteration: mass (kg) and
radius_change (m, from the model's radius); NaN keeps the value in force.)")
      .def("iterate", &PythonPlanner::Iterate, py::arg("n") = 1,
           R"(Runs n iterations from the last state (the GIL released) and returns a report dict of
each: cost, warm_start_cost, alpha (0: no step accepted), regularization, line_search_rollouts,
improved, gains_shift and the phases' wall times rollout_ms, derivatives_ms, backward_ms,
forward_ms, total_ms.)")
      .def("reset", &PythonPlanner::Reset, "Forgets the warm start (and the plan).")
      .def_property_readonly("states", &PythonPlanner::States, "the plan's states on knots 0..N: (N+1) x nx")
      .def_property_readonly("controls", &PythonPlanner::Controls, "the plan's controls on knots 0..N-1: N x nu")
      .def_property_readonly("gains", &PythonPlanner::Gains,
                             "the feedback gains K on knots 0..N-1: N x nu x ndx (u = u_k + K_k (x - x_k), x - x_k in "
                             "the tangent space)")
      .def_property_readonly("contact_forces", &PythonPlanner::ContactForces,
                             "the planned contacts' generalized forces on knots 0..N-1: N x nv")
      .def_property_readonly("times", &PythonPlanner::KnotTimes, "the knots' times (s): N+1")
      .def_property_readonly("cost", &PythonPlanner::Cost, "the plan's cost")
      .def_property_readonly("task", &PythonPlanner::task)
      .def_property_readonly("horizon", &PythonPlanner::horizon, "knots N")
      .def_property_readonly("timestep", &PythonPlanner::timestep, "seconds between knots")
      .def_property_readonly("object_mass", &PythonPlanner::object_mass,
                             "the mass (kg) the planner gives the object (NaN: the model has none)")
      .def_property_readonly("object_radius_change", &PythonPlanner::object_radius_change,
                             "the change of the object's radius (m) the planner plans with (NaN: no cylinder)");
}

}  // namespace dexmpc::python
