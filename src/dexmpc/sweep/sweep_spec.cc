#include "dexmpc/sweep/sweep_spec.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dexmpc/config/toml_reader.h"
#include "dexmpc/core/error.h"
#include "dexmpc/experiments/run_options.h"

namespace dexmpc {
namespace {

// A parameter: a run option (a row of experiments/run_options.h, which gives its command-line
// option and its range) in the spec's unit, or one of the push experiment's event options
// (`dexmpc experiment push --object-push-force`, not a run option) with its own option and range.
// The spec's keys carry their unit ("_mm"), so a spec file reads as it always has.
struct ParameterInfo {
  const char* name;
  const char* run_option;  // the run option's name; nullptr for an event option
  double to_option;        // the factor from the spec's unit to the option's
  const char* experiment = "";  // the experiment it applies to ("" for all)
  const char* event_option = nullptr;
  double min = 0, max = 0;  // an event option's range, in the spec's unit
  bool integer = false;     // drawn only as a fixed value or a choice of integers
};

constexpr ParameterInfo kParameters[] = {
    {"object_mass_kg", "object_mass", 1},
    {"object_radius_delta_mm", "object_radius_delta", 1e-3},
    {"fingertip_friction", "fingertip_friction", 1},
    {"mocap_noise_mm", "mocap_noise", 1e-3},
    {"mocap_latency_ms", "mocap_latency", 1e-3},
    {"planner_latency_ms", "latency", 1e-3},
    {"pd_gain_scale", "pd_gain_scale", 1},
    {"object_push_n", nullptr, 1, "push", "--object-push-force", 0, 100},
    {"object_push_azimuth_deg", nullptr, 1, "push", "--object-push-azimuth", -1e4, 1e4},
    {"object_push_elevation_deg", nullptr, 1, "push", "--object-push-elevation", -90, 90},
    {"object_push_time_s", nullptr, 1, "push", "--object-push-time", 1, 1e3},
    {"arm_push_n", nullptr, 1, "push", "--arm-push-force", 0, 100},
    {"arm_push_azimuth_deg", nullptr, 1, "push", "--arm-push-azimuth", -1e4, 1e4},
    {"arm_push_elevation_deg", nullptr, 1, "push", "--arm-push-elevation", -90, 90},
    {"arm_push_time_s", nullptr, 1, "push", "--arm-push-time", 1, 1e3},
    {"arm_push_arm", nullptr, 1, "push", "--arm-push-arm", 0, 64, true},
};

// The run option's row of a parameter; nullptr for an event option.
const RunOption* RunOptionOf(const ParameterInfo& p) {
  if (!p.run_option) return nullptr;
  const RunOption* row = FindRunOption(p.run_option);
  if (!row) throw std::logic_error(std::string("sweep parameter ") + p.name + ": no run option " + p.run_option);
  return row;
}

const ParameterInfo* FindParameter(const std::string& name) {
  for (const ParameterInfo& p : kParameters) {
    if (name == p.name) return &p;
  }
  return nullptr;
}

// SplitMix64's finalizer: a bijective mix of 64 bits.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint64_t HashName(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

// A uniform number in [0, 1) for (seed, run, parameter).
double Uniform(std::uint64_t seed, int run, const std::string& name) {
  const std::uint64_t bits = Mix(Mix(seed) ^ Mix(static_cast<std::uint64_t>(run) + 1) ^ HashName(name));
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

void CheckValue(const std::string& path, const ParameterInfo& info, double v) {
  if (const RunOption* row = RunOptionOf(info)) {
    RunOptions scratch;
    try {
      SetRunOption(*row, v * info.to_option, &scratch);
    } catch (const RunOptionError& e) {
      std::ostringstream s;
      s << "value " << v << ": " << e.what();
      throw InputError(path, std::string("parameters.") + info.name, s.str());
    }
    return;
  }
  if (!(v >= info.min && v <= info.max)) {
    std::ostringstream s;
    s << "value " << v << " is outside [" << info.min << ", " << info.max << "]";
    throw InputError(path, std::string("parameters.") + info.name, s.str());
  }
}

SweepParameter ReadParameter(const TomlTable& parameters, const std::string& name, const toml::node& node) {
  const std::string& path = parameters.path();
  const std::string key = parameters.Key(name);
  const ParameterInfo* info = FindParameter(name);
  if (!info) {
    std::string known;
    for (const ParameterInfo& p : kParameters) known += (known.empty() ? "" : ", ") + std::string(p.name);
    throw InputError(path, key, "unknown parameter (known: " + known + ")");
  }
  SweepParameter p;
  p.name = name;
  if (const toml::array* range = node.as_array()) {
    if (range->size() != 2) throw InputError(path, key, "a range is [low, high] (" + TomlLine(node) + ")");
    p.low = parameters.NumberOf(*range->get(0), name);
    p.high = parameters.NumberOf(*range->get(1), name);
    if (p.low > p.high) throw InputError(path, key, "low end above the high end (" + TomlLine(node) + ")");
  } else if (const toml::table* t = node.as_table()) {
    const toml::array* choice = (*t)["choice"].as_array();
    if (!choice || choice->empty() || t->size() != 1) {
      throw InputError(path, key, "a table must be { choice = [v1, v2, ...] } (" + TomlLine(node) + ")");
    }
    for (const toml::node& v : *choice) p.choice.push_back(parameters.NumberOf(v, name));
  } else {
    p.low = p.high = parameters.NumberOf(node, name);
  }
  if (info->integer) {
    if (p.choice.empty() && p.low != p.high) throw InputError(path, key, "an integer: a fixed value or { choice = [...] }");
    for (double v : p.choice.empty() ? std::vector<double>{p.low} : p.choice) {
      if (v != std::floor(v)) throw InputError(path, key, "must be an integer");
    }
  }
  for (double v : p.choice) CheckValue(path, *info, v);
  if (p.choice.empty()) {
    CheckValue(path, *info, p.low);
    CheckValue(path, *info, p.high);
  }
  return p;
}

}  // namespace

std::vector<std::string> SweepParameterNames() {
  std::vector<std::string> names;
  for (const ParameterInfo& p : kParameters) names.push_back(p.name);
  return names;
}

SweepSpec ReadSweepSpec(const std::string& path) {
  const toml::table file = ParseTomlFile(path);
  TomlTable top(path, &file);
  SweepSpec spec;
  spec.path = path;
  spec.experiment = top.RequireString("experiment");
  spec.runs = static_cast<int>(top.RequireInteger("runs", 1, 100000));
  int64_t seed = 0;
  if (top.ReadInteger("seed", &seed, 0, std::numeric_limits<int64_t>::max())) spec.seed = static_cast<std::uint64_t>(seed);
  top.ReadNumber("timeout_s", &spec.timeout_s, 1, kMaxSweepTimeout);
  top.ReadStrings("args", &spec.args);
  const TomlTable parameters = top.Table("parameters");
  if (parameters.table()) {
    for (const auto& [name, value] : *parameters.table()) {
      spec.parameters.push_back(ReadParameter(parameters, std::string(name.str()), value));
    }
  }
  top.RejectUnreadKeys();
  for (const SweepParameter& p : spec.parameters) {
    const ParameterInfo* info = FindParameter(p.name);
    if (info->experiment[0] != '\0' && spec.experiment != info->experiment) {
      throw InputError(path, "parameters." + p.name,
                       std::string("applies to the ") + info->experiment + " experiment only, not " + spec.experiment);
    }
  }
  return spec;
}

std::vector<double> DrawRun(const SweepSpec& spec, int run) {
  std::vector<double> values;
  for (const SweepParameter& p : spec.parameters) {
    const double u = Uniform(spec.seed, run, p.name);
    if (!p.choice.empty()) {
      const size_t i = std::min(p.choice.size() - 1, static_cast<size_t>(u * p.choice.size()));
      values.push_back(p.choice[i]);
    } else {
      values.push_back(p.low + u * (p.high - p.low));
    }
  }
  return values;
}

std::vector<std::string> ParameterArguments(const std::string& name, double value) {
  const ParameterInfo* info = FindParameter(name);
  if (!info) throw InputError("", name, "unknown sweep parameter");
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", value * info->to_option);
  const RunOption* row = RunOptionOf(*info);
  return {row ? CommandLineFlag(*row) : std::string(info->event_option), text};
}

}  // namespace dexmpc
