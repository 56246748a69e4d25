#include "dexmpc/experiments/run_options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <type_traits>

namespace dexmpc {
namespace {

RunOption Row(const char* name, const char* help, const char* unit, RunOptionKind kind, RunOptionGroup group) {
  RunOption r;
  r.name = name;
  r.help = help;
  r.unit = unit;
  r.kind = kind;
  r.group = group;
  return r;
}

// The rows' makers. F is a captureless generic lambda giving the field of a RunOptions (const or
// not): [](auto& o) -> auto& { return o.plant.mocap_latency; }.
template <typename F>
RunOption Number(const char* name, const char* help, const char* unit, RunOptionGroup group, double min, double max,
                 F) {
  RunOption r = Row(name, help, unit, RunOptionKind::kNumber, group);
  r.min = min;
  r.max = max;
  r.set = [](RunOptions* o, const RunOptionValue& v) { F{}(*o) = std::get<double>(v); };
  r.get = [](const RunOptions& o) { return RunOptionValue(static_cast<double>(F{}(o))); };
  return r;
}

template <typename F>
RunOption Integer(const char* name, const char* help, RunOptionGroup group, double min, double max, F) {
  RunOption r = Row(name, help, "", RunOptionKind::kInteger, group);
  r.min = min;
  r.max = max;
  r.set = [](RunOptions* o, const RunOptionValue& v) {
    auto& field = F{}(*o);
    field = static_cast<std::remove_reference_t<decltype(field)>>(std::get<double>(v));
  };
  r.get = [](const RunOptions& o) { return RunOptionValue(static_cast<double>(F{}(o))); };
  return r;
}

template <typename F>
RunOption Flag(const char* name, const char* help, RunOptionGroup group, F) {
  RunOption r = Row(name, help, "", RunOptionKind::kFlag, group);
  r.set = [](RunOptions* o, const RunOptionValue& v) { F{}(*o) = std::get<bool>(v); };
  r.get = [](const RunOptions& o) { return RunOptionValue(static_cast<bool>(F{}(o))); };
  return r;
}

template <typename F>
RunOption Text(const char* name, const char* help, RunOptionGroup group, F) {
  RunOption r = Row(name, help, "", RunOptionKind::kText, group);
  r.set = [](RunOptions* o, const RunOptionValue& v) { F{}(*o) = std::get<std::string>(v); };
  r.get = [](const RunOptions& o) { return RunOptionValue(std::string(F{}(o))); };
  return r;
}

template <typename E, typename F>
RunOption Choice(const char* name, const char* help, RunOptionGroup group, F) {
  RunOption r = Row(name, help, "", RunOptionKind::kChoice, group);
  r.choices = NamesOf<E>();
  r.set = [](RunOptions* o, const RunOptionValue& v) { F{}(*o) = *FromName<E>(std::get<std::string>(v)); };
  r.get = [](const RunOptions& o) { return RunOptionValue(std::string(NameOf(F{}(o)))); };
  return r;
}

// The mode has no value of its own until a command or an experiment gives it one.
RunOption ModeRow() {
  RunOption r = Row("mode", "lockstep or realtime (default: the experiment's, else lockstep)", "",
                    RunOptionKind::kChoice, kCommandLineOptions);
  r.choices = NamesOf<AgentMode>();
  r.set = [](RunOptions* o, const RunOptionValue& v) { o->loop.mode = FromName<AgentMode>(std::get<std::string>(v)); };
  r.get = [](const RunOptions& o) { return RunOptionValue(std::string(o.loop.mode ? NameOf(*o.loop.mode) : "")); };
  return r;
}

std::vector<RunOption> MakeTable() {
  return {
      Choice<PlantKind>("plant",
                        "world: the world model through the robot and its PD controller; planning: the planning "
                        "model as its own world; distributed: the world through the distributed system's nodes, in "
                        "one process",
                        kPlantOptions, [](auto& o) -> auto& { return o.plant.plant; }),
      Number("link_loss", "plant distributed: each network link loses this fraction", "", kPlantOptions, 0, 1,
             [](auto& o) -> auto& { return o.plant.network.loss; }),
      Number("link_jitter", "plant distributed: and delays each datagram by up to this", "s", kPlantOptions, 0, 0.1,
             [](auto& o) -> auto& { return o.plant.network.jitter; }),
      Number("link_duplication", "plant distributed: and duplicates this fraction", "", kPlantOptions, 0, 1,
             [](auto& o) -> auto& { return o.plant.network.duplication; }),
      Number("link_reordering", "plant distributed: and holds this fraction back 2 ms (reordering)", "",
             kPlantOptions, 0, 1, [](auto& o) -> auto& { return o.plant.network.reordering; }),
      Choice<StateSource>("state", "the planner's state: estimate (encoders and motion capture) or truth (a diagnostic)",
                          kPlantOptions, [](auto& o) -> auto& { return o.plant.state; }),
      Flag("mass_identification",
           "plan with the object mass the estimator identifies in the fingers (off: the model's mass)", kPlantOptions,
           [](auto& o) -> auto& { return o.plant.identify_mass; }),
      Flag("radius_identification",
           "plan with the object radius the estimator identifies in the fingers (off: the model's radius)",
           kPlantOptions, [](auto& o) -> auto& { return o.plant.identify_radius; }),
      Number("torque_limit", "the drivers' torque saturation at each Phantom joint (the processes: the config's [limits])",
             "N m", kPlantOptions, 0.001, 10, [](auto& o) -> auto& { return o.plant.limits.torque_limit; }),
      Number("velocity_limit", "the drivers' velocity cut and the targets' speed limit at each joint", "rad/s",
             kPlantOptions, 0.01, 100, [](auto& o) -> auto& { return o.plant.limits.velocity_limit; }),
      Number("target_slew_rate", "the drivers' slew limit: the most a joint's target moves per second", "rad/s",
             kPlantOptions, 0.01, 1000, [](auto& o) -> auto& { return o.plant.limits.slew_rate; }),
      Number("joint_range_margin", "the drivers keep the joints' targets this far inside the Phantom's ranges",
             "rad", kPlantOptions, 0, 0.5, [](auto& o) -> auto& { return o.plant.limits.range_margin; }),
      Text("latency_log", "record encoders and mocap in this file for `dexmpc calibrate latency`", kPlantOptions,
           [](auto& o) -> auto& { return o.plant.latency_log; }),

      Number("mocap_latency", "delay of the simulated motion capture", "s", kWorldOptions, 0, 0.2,
             [](auto& o) -> auto& { return o.plant.mocap_latency; }),
      Number("mocap_noise", "noise of the simulated motion capture per coordinate, std", "m", kWorldOptions, 0, 0.01,
             [](auto& o) -> auto& { return o.plant.mocap_noise; }),
      Number("object_mass", "the world's object mass (default: the world model's)", "kg", kWorldOptions, 1e-3, 10,
             [](auto& o) -> auto& { return o.plant.variation.object_mass; }),
      Number("object_radius_delta", "added to the world's object radius, lip included", "m", kWorldOptions, -0.02,
             0.02, [](auto& o) -> auto& { return o.plant.variation.object_radius_delta; }),
      Number("fingertip_friction",
             "sliding friction of the world's fingertip-object contacts (default: the world model's)", "",
             kWorldOptions, 0, 10, [](auto& o) -> auto& { return o.plant.variation.fingertip_friction; }),
      Choice<WorldHiddenErrors>("hidden_errors",
                                "the world's hidden kinematic and arm-dynamics errors: default (drawn from the seed) or none (a "
                                "diagnostic)",
                                kWorldOptions, [](auto& o) -> auto& { return o.plant.hidden_errors; }),
      Text("world", "world model file (default: the task's task:world)", kWorldOptions,
           [](auto& o) -> auto& { return o.plant.world; }),
      Integer("seed", "seed of the simulated world's random sources", kWorldOptions, 0, 4294967295.0,
              [](auto& o) -> auto& { return o.plant.seed; }),

      Number("pd_gain_scale", "scale of the PD gains", "", kControllerOptions, 1e-3, 100,
             [](auto& o) -> auto& { return o.plant.pd_gain_scale; }),
      Number("feedforward", "fraction of the plan's torques added to the PD torques", "", kControllerOptions, 0, 1,
             [](auto& o) -> auto& { return o.plant.feedforward; }),
      Number("contact_feedforward", "fraction of the plan's contact torques added to the PD torques", "",
             kControllerOptions, 0, 2, [](auto& o) -> auto& { return o.plant.contact_feedforward; }),
      Number("plan_blend",
             "blend plan switches at the PD controllers over this fraction of the time between plans (0: none)", "",
             kControllerOptions, 0, 4, [](auto& o) -> auto& { return o.plant.plan_blend; }),
      Number("plan_lead", "the PD controllers take the plan's targets this far ahead of their time (a diagnostic)",
             "s", kControllerOptions, 0, 0.1, [](auto& o) -> auto& { return o.plant.plan_lead; }),
      Choice<SphereCylinderCollider>("sphere_cylinder",
                                     "sphere-cylinder collision of the planner and the world: analytic (exact) or "
                                     "mujoco (MuJoCo 2.2.2's MPR)",
                                     kControllerOptions, [](auto& o) -> auto& { return o.plant.sphere_cylinder; }),
      Number("estimator_latency",
             "the motion capture's delay the estimator assumes (`dexmpc calibrate latency` measures it)", "s",
             kControllerOptions, 0, 0.2, [](auto& o) -> auto& { return o.plant.estimator_latency; }),
      Number("estimator_marker_noise", "the marker noise per coordinate the estimator assumes, std", "m",
             kControllerOptions, 1e-5, 0.01, [](auto& o) -> auto& { return o.plant.estimator_marker_noise; }),
      Text("calibration",
           "calibration file: kinematic (from `dexmpc calibrate kinematics`) or dynamics (from `dexmpc "
           "calibrate dynamics`, with the kinematic file it names); default: the task's task:calibration; or none",
           kControllerOptions, [](auto& o) -> auto& { return o.plant.calibration; }),

      Integer("threads", "planner threads", kPlannerOptions, 1, 1024, [](auto& o) -> auto& { return o.loop.threads; }),
      Integer("iterations", "iLQG iterations per update (0: the task's)", kPlannerOptions, 0, 10000,
              [](auto& o) -> auto& { return o.loop.iterations; }),

      Number("latency", "lockstep: the time from a plan's state to its use (default: the experiment's, else 0.02 s)",
             "s", kLoopOptions, 0, 1, [](auto& o) -> auto& { return o.loop.latency; }),
      Number("min_plan_period",
             "the time between plan starts, at least (both modes; 0: as fast as the planner goes)",
             "s", kLoopOptions, 0, 1, [](auto& o) -> auto& { return o.loop.min_period; }),

      ModeRow(),
      Text("video", "write an mp4 of the world with the plan's trace (needs a display: xvfb-run)",
           kCommandLineOptions, [](auto& o) -> auto& { return o.loop.video; }),
  };
}

std::string Format(double x) {
  std::ostringstream s;
  s << std::setprecision(10) << x;
  return s.str();
}

// "20 kg", "0.5".
std::string WithUnit(double x, const char* unit) { return Format(x) + (unit[0] ? std::string(" ") + unit : ""); }

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void Check(const RunOption& r, const RunOptionValue& v) {
  const std::string name = r.name;
  switch (r.kind) {
    case RunOptionKind::kNumber:
    case RunOptionKind::kInteger: {
      const double* x = std::get_if<double>(&v);
      if (!x || std::isnan(*x)) throw RunOptionError(name + ": expected a number");
      if (r.kind == RunOptionKind::kInteger && *x != std::floor(*x)) {
        throw RunOptionError(name + ": " + Format(*x) + " is not an integer");
      }
      if (*x < r.min) throw RunOptionError(name + ": " + WithUnit(*x, r.unit) + " is below its minimum " + WithUnit(r.min, r.unit));
      if (*x > r.max) throw RunOptionError(name + ": " + WithUnit(*x, r.unit) + " is above its maximum " + WithUnit(r.max, r.unit));
      return;
    }
    case RunOptionKind::kFlag:
      if (!std::holds_alternative<bool>(v)) throw RunOptionError(name + ": expected true or false");
      return;
    case RunOptionKind::kText:
      if (!std::holds_alternative<std::string>(v)) throw RunOptionError(name + ": expected a text");
      return;
    case RunOptionKind::kChoice: {
      const std::string* s = std::get_if<std::string>(&v);
      if (!s) throw RunOptionError(name + ": expected one of " + Join(r.choices));
      for (const std::string& c : r.choices) {
        if (*s == c) return;
      }
      throw RunOptionError(name + ": '" + *s + "' is none of " + Join(r.choices));
    }
  }
}

}  // namespace

bool RunOptions::operator==(const RunOptions& other) const {
  for (const RunOption& r : RunOptionTable()) {
    if (RunOptionText(r, *this) != RunOptionText(r, other)) return false;
  }
  return true;
}

const std::vector<RunOption>& RunOptionTable() {
  static const std::vector<RunOption> table = MakeTable();
  return table;
}

const RunOption* FindRunOption(std::string_view name) {
  for (const RunOption& r : RunOptionTable()) {
    if (name == r.name) return &r;
  }
  return nullptr;
}

std::string CommandLineFlag(const RunOption& option) {
  std::string flag = option.kind == RunOptionKind::kFlag ? "--no-" : "--";
  for (const char* c = option.name; *c; ++c) flag += *c == '_' ? '-' : *c;
  return flag;
}

void SetRunOption(const RunOption& option, const RunOptionValue& value, RunOptions* options) {
  Check(option, value);
  option.set(options, value);
}

void SetRunOptionText(const RunOption& option, const std::string& text, RunOptions* options) {
  switch (option.kind) {
    case RunOptionKind::kNumber:
    case RunOptionKind::kInteger: {
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0') throw RunOptionError(std::string(option.name) + ": '" + text + "' is not a number");
      SetRunOption(option, x, options);
      return;
    }
    case RunOptionKind::kFlag:
      if (text != "true" && text != "false") throw RunOptionError(std::string(option.name) + ": expected true or false");
      SetRunOption(option, text == "true", options);
      return;
    case RunOptionKind::kText:
    case RunOptionKind::kChoice:
      SetRunOption(option, text, options);
      return;
  }
}

std::string RunOptionText(const RunOption& option, const RunOptions& options) {
  const RunOptionValue v = option.get(options);
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  const double x = std::get<double>(v);
  if (std::isnan(x)) return "";
  char text[40];
  std::snprintf(text, sizeof text, option.kind == RunOptionKind::kInteger ? "%.0f" : "%.17g", x);
  return text;
}

std::string RunOptionRange(const RunOption& option) {
  switch (option.kind) {
    case RunOptionKind::kNumber:
    case RunOptionKind::kInteger:
      return Format(option.min) + " to " + WithUnit(option.max, option.unit);
    case RunOptionKind::kChoice:
      return Join(option.choices);
    case RunOptionKind::kFlag:
    case RunOptionKind::kText:
      break;
  }
  return "";
}

std::string RunOptionHelp(const RunOption& option, const RunOptions& defaults) {
  std::string notes = RunOptionRange(option);
  std::string value = RunOptionText(option, defaults);
  if (option.kind == RunOptionKind::kNumber && !value.empty()) value = Format(std::get<double>(option.get(defaults)));
  if (option.kind == RunOptionKind::kFlag) {
    notes = value == "true" ? "on by default" : "off by default";
  } else if (!value.empty()) {
    notes += (notes.empty() ? "" : "; ") + std::string("default ") + value + (option.unit[0] ? std::string(" ") + option.unit : "");
  }
  return std::string(option.help) + (notes.empty() ? "" : " (" + notes + ")");
}

std::vector<std::string> RunOptionArguments(const RunOptions& options, unsigned groups) {
  std::vector<std::string> arguments;
  for (const RunOption& r : RunOptionTable()) {
    if (!(r.group & groups)) continue;
    const std::string text = RunOptionText(r, options);
    if (r.kind == RunOptionKind::kFlag) {
      if (text == "false") arguments.push_back(CommandLineFlag(r));
    } else if (!text.empty()) {
      arguments.insert(arguments.end(), {CommandLineFlag(r), text});
    }
  }
  return arguments;
}

void ReadRunOptionArguments(const std::vector<std::string>& arguments, RunOptions* options) {
  for (size_t i = 0; i < arguments.size(); ++i) {
    const RunOption* option = nullptr;
    for (const RunOption& r : RunOptionTable()) {
      if (arguments[i] == CommandLineFlag(r)) option = &r;
    }
    if (!option) throw RunOptionError("'" + arguments[i] + "' is no run option");
    if (option->kind == RunOptionKind::kFlag) {
      SetRunOption(*option, false, options);
      continue;
    }
    if (i + 1 == arguments.size()) throw RunOptionError(arguments[i] + ": the value is missing");
    SetRunOptionText(*option, arguments[++i], options);
  }
}

}  // namespace dexmpc
