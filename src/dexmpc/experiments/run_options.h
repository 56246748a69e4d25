/// \file
/// The run options: one table of every option of a run (the plant's, the world's, the
/// controller's, the planner's and the loop's) that the command line (apps/dexmpc/plant_options.h,
/// CLI11), the Python module (python/run_options.h), the sweep's parameters (sweep/sweep_spec.h)
/// and the launcher's argv (processes/launcher.h) accept. Each row has the option's one name, its
/// help, unit and range (or choices), and sets and reads its field of RunOptions; the range checks
/// live here, so every edge refuses a value with the same words.
///
/// A row's name is snake_case ("object_mass"): Python's keyword is the name, the command line's
/// option is --name with dashes (--object-mass). A flag is on by default, and the command line
/// turns it off with --no-name (--no-mass-identification).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dexmpc/experiments/loop_agent.h"
#include "dexmpc/experiments/plant_factory.h"
#include "dexmpc/experiments/run_choices.h"

namespace dexmpc {

/// Everything a run's options set.
struct RunOptions {
  PlantOptions plant;
  LoopOptions loop;
  bool operator==(const RunOptions&) const;  ///< every row's value (RunOptionText) alike
};

/// Which commands take an option (bits; a row is in one group).
enum RunOptionGroup : unsigned {
  kPlantOptions = 1,       ///< the in-process plant's: plant, links, state, identification, latency log
  kWorldOptions = 2,       ///< the simulated world's: every process of a distributed set takes them
  kControllerOptions = 4,  ///< the controller's (PD, feedforward, estimator, calibration, collider): the same
  kPlannerOptions = 8,     ///< the planner's threads and iterations: the control process takes them too
  kLoopOptions = 16,       ///< the agent's latency and plan period (in-process runs)
  kCommandLineOptions = 32,  ///< the mode and the video: the command line's in-process runs alone
  kAllRunOptions = 63,
};

enum class RunOptionKind {
  kNumber,   ///< a double in [min, max]
  kInteger,  ///< an integer in [min, max]
  kFlag,     ///< a bool, true by default
  kText,     ///< a file name ("": the default)
  kChoice,   ///< one of `choices` (an enum of run_choices.h)
};

/// A value as the edges hand it over: a number (kNumber, kInteger), a bool (kFlag) or a text
/// (kText, kChoice).
using RunOptionValue = std::variant<double, bool, std::string>;

/// A value outside an option's range or choices, or of the wrong kind; what() names the option
/// and the bound ("object_mass: 20 kg is above its maximum 10 kg").
class RunOptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct RunOption {
  const char* name = "";  ///< snake_case: Python's keyword; the command line's --name-with-dashes
  const char* help = "";  ///< what it sets, for the command line's help and Python's docstring
  const char* unit = "";  ///< SI ("kg", "s", "m"), "" for a ratio, a count or a text
  RunOptionKind kind = RunOptionKind::kNumber;
  RunOptionGroup group = kPlantOptions;
  double min = 0, max = 0;           ///< kNumber, kInteger: the range, inclusive
  std::vector<std::string> choices;  ///< kChoice: every name
  /// Set a checked value of the row's kind; read it (NaN or "" for a value left to its default
  /// source: the world model's mass, the experiment's mode, the task's calibration).
  void (*set)(RunOptions* options, const RunOptionValue& value) = nullptr;
  RunOptionValue (*get)(const RunOptions& options) = nullptr;
};

/// Every row, in the command line's help order.
const std::vector<RunOption>& RunOptionTable();
/// The row named `name` (snake_case); nullptr for none.
const RunOption* FindRunOption(std::string_view name);
/// The command line's spelling: --object-mass; a flag's --no-mass-identification.
std::string CommandLineFlag(const RunOption& option);

/// Checks value against the row's kind and range or choices and sets it. Throws RunOptionError.
void SetRunOption(const RunOption& option, const RunOptionValue& value, RunOptions* options);
/// The same from text (the command line's and the launcher's argv): a number, or a choice's name.
/// A flag's text is "true" or "false".
void SetRunOptionText(const RunOption& option, const std::string& text, RunOptions* options);
/// The value as text that SetRunOptionText reads back to the same value (numbers to 17
/// significant digits); "" for a value left to its default source.
std::string RunOptionText(const RunOption& option, const RunOptions& options);
/// Both ends of a range or a choice's names: "0.001 to 10 kg", "world, planning".
std::string RunOptionRange(const RunOption& option);
/// The row's help with its range and its value in `defaults` (the command's or the function's
/// defaults), as the command line's help and Python's docstring show it: "delay of the simulated
/// motion capture (0 to 0.2 s; default 0.011 s)".
std::string RunOptionHelp(const RunOption& option, const RunOptions& defaults);

/// The command-line arguments that set every option of `groups` to its value in `options` (a
/// value left to its default source is left out, a flag appears only when off): what the launcher
/// forwards to its processes. ReadRunOptionArguments reads them back to the same values.
std::vector<std::string> RunOptionArguments(const RunOptions& options, unsigned groups);
/// Reads arguments as RunOptionArguments writes them (--flag value ... and --no-flag). Throws
/// RunOptionError for an argument that is no option or misses its value, or a value out of range.
void ReadRunOptionArguments(const std::vector<std::string>& arguments, RunOptions* options);

}  // namespace dexmpc
