#include "dexmpc/experiments/scenario.h"

#include <algorithm>
#include <filesystem>

#include "dexmpc/core/data_directory.h"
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

// The built-in experiments and the model folders that hold them (models/FOLDER/experiments/).
struct BuiltIn {
  const char* name;
  const char* folder;
};
constexpr BuiltIn kBuiltIns[] = {{"lift-drop", "phantom_lift"},  {"track", "phantom_lift"},
                                 {"move-bases", "phantom_lift"}, {"push", "phantom_lift"},
                                 {"rotate-90", "phantom_rotate"}};

// The built-in experiment of that name, or nullptr.
const BuiltIn* FindBuiltIn(const std::string& name) {
  for (const BuiltIn& b : kBuiltIns) {
    if (name == b.name) return &b;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> ScenarioNames() {
  std::vector<std::string> names;
  for (const BuiltIn& b : kBuiltIns) names.push_back(b.name);
  return names;
}

std::string ScenarioNameList() {
  std::string list;
  for (const BuiltIn& b : kBuiltIns) list += (list.empty() ? "" : ", ") + std::string(b.name);
  return list;
}

std::string BuiltInExperimentFile(const std::string& name) {
  const BuiltIn* b = FindBuiltIn(name);
  if (!b) throw InputError("", "experiment '" + name + "'", "is not a built-in experiment");
  return DataPath("models/" + std::string(b->folder) + "/experiments/" + name + ".toml");
}

std::unique_ptr<Scenario> MakeScenario(const std::string& name_or_file, const ScenarioSettings& settings) {
  std::string path = name_or_file;
  if (FindBuiltIn(name_or_file)) {
    path = BuiltInExperimentFile(name_or_file);
  } else if (!std::filesystem::is_regular_file(name_or_file)) {
    throw InputError("", "experiment '" + name_or_file + "'", "neither a built-in experiment (" + ScenarioNameList() + ") nor a file");
  }
  return std::make_unique<FileExperiment>(LoadExperimentFile(path, settings.events));
}

}  // namespace dexmpc
