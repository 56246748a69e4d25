#include "python/run_options.h"

#include <functional>
#include <vector>

namespace dexmpc::python {
namespace {

struct Option {
  const char* name;
  const char* doc;
  std::function<void(const py::handle&, RunOptions*)> set;
};

template <typename T>
T Cast(const py::handle& value, const char* name) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(name) + ": cannot take " + std::string(py::repr(value)));
  }
}

std::string Choice(const py::handle& value, const char* name, const std::vector<std::string>& choices) {
  const std::string s = Cast<std::string>(value, name);
  std::string list;
  for (const std::string& c : choices) {
    if (s == c) return s;
    list += (list.empty() ? "" : ", ") + c;
  }
  throw py::value_error(std::string(name) + ": '" + s + "' is none of " + list);
}

double AtLeast(const py::handle& value, const char* name, double min) {
  const double x = Cast<double>(value, name);
  if (!(x >= min)) throw py::value_error(std::string(name) + ": expected at least " + std::to_string(min));
  return x;
}

const std::vector<Option>& Options() {
  static const std::vector<Option> options = {
      {"plant", "'world' (default: the world model through the simulated robot), 'planning' or 'distributed'",
       [](const py::handle& v, RunOptions* o) { o->plant.plant = Choice(v, "plant", {"world", "planning", "distributed"}); }},
      {"state", "the planner's state: 'estimate' (default: encoders and motion capture) or 'truth'",
       [](const py::handle& v, RunOptions* o) { o->plant.state = Choice(v, "state", {"estimate", "truth"}); }},
      {"calibration", "a kinematic calibration file, 'none', or None (default: the task's task:calibration)",
       [](const py::handle& v, RunOptions* o) { o->plant.calibration = v.is_none() ? "" : Cast<std::string>(v, "calibration"); }},
      {"world", "the world model file (default: the task's task:world)",
       [](const py::handle& v, RunOptions* o) { o->plant.world = v.is_none() ? "" : Cast<std::string>(v, "world"); }},
      {"latency", "seconds from a plan's state to its use (default 0.02)",
       [](const py::handle& v, RunOptions* o) { o->loop.latency = AtLeast(v, "latency", 0); }},
      {"min_plan_period", "seconds between plan starts, at least (default 0.02; 0: as fast as the planner goes)",
       [](const py::handle& v, RunOptions* o) { o->loop.min_period = AtLeast(v, "min_plan_period", 0); }},
      {"threads", "planner threads (default 2)",
       [](const py::handle& v, RunOptions* o) { o->loop.threads = static_cast<int>(AtLeast(v, "threads", 1)); }},
      {"iterations", "iLQG iterations per update (default 0: the task's)",
       [](const py::handle& v, RunOptions* o) { o->loop.iterations = static_cast<int>(AtLeast(v, "iterations", 0)); }},
      {"pd_gain_scale", "scale of the PD gains (default 1)",
       [](const py::handle& v, RunOptions* o) { o->plant.pd_gain_scale = Cast<double>(v, "pd_gain_scale"); }},
      {"feedforward", "fraction of the plan's torques added to the PD torques (default 0)",
       [](const py::handle& v, RunOptions* o) { o->plant.feedforward = Cast<double>(v, "feedforward"); }},
      {"contact_feedforward", "fraction of the plan's contact torques added (default 0.8)",
       [](const py::handle& v, RunOptions* o) { o->plant.contact_feedforward = Cast<double>(v, "contact_feedforward"); }},
      {"plan_blend", "plan switches blended over this fraction of the time between plans (default 1; 0: at once)",
       [](const py::handle& v, RunOptions* o) { o->plant.plan_blend = AtLeast(v, "plan_blend", 0); }},
      {"sphere_cylinder", "'analytic' (default: exact) or 'mujoco' (MPR): the fingertip-lip collision of every model in the process",
       [](const py::handle& v, RunOptions* o) {
         o->plant.sphere_cylinder = Choice(v, "sphere_cylinder", {"mujoco", "analytic"});
       }},
      {"identify_mass", "the estimator identifies the held object's mass for the planner (default True)",
       [](const py::handle& v, RunOptions* o) { o->plant.identify_mass = Cast<bool>(v, "identify_mass"); }},
      {"identify_radius", "the estimator identifies the held object's radius for the planner (default True)",
       [](const py::handle& v, RunOptions* o) { o->plant.identify_radius = Cast<bool>(v, "identify_radius"); }},
      {"mocap_latency", "the simulated motion capture's delay (s)",
       [](const py::handle& v, RunOptions* o) { o->plant.mocap_latency = AtLeast(v, "mocap_latency", 0); }},
      {"mocap_noise", "its noise per coordinate, std (m)",
       [](const py::handle& v, RunOptions* o) { o->plant.mocap_noise = AtLeast(v, "mocap_noise", 0); }},
      {"estimator_latency", "the motion capture's delay the estimator assumes (s)",
       [](const py::handle& v, RunOptions* o) { o->plant.estimator_latency = AtLeast(v, "estimator_latency", 0); }},
      {"estimator_marker_noise", "the marker noise the estimator assumes, std (m)",
       [](const py::handle& v, RunOptions* o) { o->plant.estimator_marker_noise = AtLeast(v, "estimator_marker_noise", 0); }},
      {"object_mass", "the world's object mass (kg; default the world model's)",
       [](const py::handle& v, RunOptions* o) { o->plant.variation.object_mass = Cast<double>(v, "object_mass"); }},
      {"object_radius_delta", "added to the world's object radius (m)",
       [](const py::handle& v, RunOptions* o) { o->plant.variation.object_radius_delta = Cast<double>(v, "object_radius_delta"); }},
      {"fingertip_friction", "sliding friction of the world's fingertip-object contacts",
       [](const py::handle& v, RunOptions* o) { o->plant.variation.fingertip_friction = Cast<double>(v, "fingertip_friction"); }},
      {"link_loss", "plant 'distributed': the fraction each network link loses",
       [](const py::handle& v, RunOptions* o) { o->plant.network.loss = Cast<double>(v, "link_loss"); }},
      {"link_jitter", "plant 'distributed': delay of each datagram up to this (s)",
       [](const py::handle& v, RunOptions* o) { o->plant.network.jitter = Cast<double>(v, "link_jitter"); }},
      {"link_duplication", "plant 'distributed': the fraction duplicated",
       [](const py::handle& v, RunOptions* o) { o->plant.network.duplication = Cast<double>(v, "link_duplication"); }},
      {"link_reordering", "plant 'distributed': the fraction held back 2 ms",
       [](const py::handle& v, RunOptions* o) { o->plant.network.reordering = Cast<double>(v, "link_reordering"); }},
  };
  return options;
}

}  // namespace

void ReadRunOptions(const py::kwargs& kwargs, RunOptions* o) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = Cast<std::string>(key, "option");
    const Option* option = nullptr;
    for (const Option& candidate : Options()) {
      if (name == candidate.name) option = &candidate;
    }
    if (!option) throw py::type_error("unknown option '" + name + "' (the options: help(dexmpc.run_loop))");
    option->set(value, o);
  }
}

std::string RunOptionsDoc() {
  std::string doc;
  for (const Option& o : Options()) doc += std::string("  ") + o.name + ": " + o.doc + "\n";
  return doc;
}

}  // namespace dexmpc::python
