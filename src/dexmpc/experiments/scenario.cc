#include "dexmpc/experiments/scenario.h"

#include <algorithm>
#include <filesystem>

#include "dexmpc/core/error.h"
#include "dexmpc/experiments/experiment_figures.h"
#include "dexmpc/experiments/experiment_timeline.h"

namespace dexmpc {
namespace {

class FileExperiment : public Scenario {
 public:
  explicit FileExperiment(ExperimentSpec spec) : spec_(std::move(spec)), timeline_(spec_) {}
  const std::string& name() const override { return spec_.name; }
  const std::string& description() const override { return spec_.description; }
  double duration() const override { return spec_.duration; }
  ExperimentSetup setup() const override { return {spec_.task, spec_.world, spec_.mode, spec_.planner_latency}; }
  void Script(double time, ClosedLoop& loop) override { timeline_.Play(time, loop); }
  ScenarioResult Summarize(const ClosedLoop& loop) const override { return SummarizeExperiment(spec_, loop); }

 private:
  ExperimentSpec spec_;
  ExperimentTimeline timeline_;  // borrows spec_
};

}  // namespace

std::vector<std::string> ScenarioNames() { return {"lift-drop", "track", "move-bases", "push"}; }

std::string BuiltInExperimentFile(const std::string& name) {
  return std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/experiments/" + name + ".toml";
}

std::unique_ptr<Scenario> MakeScenario(const std::string& name_or_file, const ScenarioSettings& settings) {
  const std::vector<std::string> names = ScenarioNames();
  std::string path = name_or_file;
  if (std::find(names.begin(), names.end(), name_or_file) != names.end()) {
    path = BuiltInExperimentFile(name_or_file);
  } else if (!std::filesystem::is_regular_file(name_or_file)) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InputError("", "experiment '" + name_or_file + "'", "neither a built-in experiment (" + known + ") nor a file");
  }
  return std::make_unique<FileExperiment>(LoadExperimentFile(path, settings.events));
}

}  // namespace dexmpc
