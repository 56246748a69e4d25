/// \file
/// A margin sweep's specification: which experiment, how many runs, and the parameters drawn for
/// each run. The file format (TOML) is documented in docs/sweep.md.
///
/// Draws are reproducible and independent: the value of parameter P in run i depends only on the
/// spec's seed, i and P's name, so adding a parameter or a run changes no other draw.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dexmpc {

/// One drawn (or fixed) parameter.
struct SweepParameter {
  std::string name;            ///< a name of SweepParameterNames(), e.g. "object_mass_kg"
  double low = 0, high = 0;    ///< uniform in [low, high] (low == high: fixed)
  std::vector<double> choice;  ///< when not empty: one of these, each equally likely
};

/// The longest a spec's timeout_s may be (s): a week.
inline constexpr double kMaxSweepTimeout = 7 * 86400;

struct SweepSpec {
  std::string path;        ///< the file it was read from (for messages)
  std::string experiment;  ///< an experiment name (dexmpc experiment NAME)
  int runs = 0;
  std::uint64_t seed = 1;  ///< run i uses world seed `seed + i` and the draws of (seed, i)
  double timeout_s = 1800;  ///< a run still going after this is killed and counted as failed (1 s to a week)
  std::vector<std::string> args;  ///< extra arguments for every run (e.g. "--threads", "1")
  std::vector<SweepParameter> parameters;  ///< in the file's (sorted) key order
};

/// Reads a spec file. Throws InputError("FILE", "KEY", problem) for a TOML syntax error (with
/// its line), an unknown key or parameter, a parameter that does not apply to the experiment, a
/// range whose low end is above its high end, or a value outside what the experiment accepts.
SweepSpec ReadSweepSpec(const std::string& path);

/// The parameters a spec may draw, in documentation order.
std::vector<std::string> SweepParameterNames();

/// The value of every parameter of spec.parameters for run `run` (0-based), in their order.
std::vector<double> DrawRun(const SweepSpec& spec, int run);

/// The command-line arguments of `dexmpc experiment` that set a parameter to `value` (units
/// converted: "planner_latency_ms" 25 gives {"--latency", "0.025"}).
std::vector<std::string> ParameterArguments(const std::string& name, double value);

}  // namespace dexmpc
