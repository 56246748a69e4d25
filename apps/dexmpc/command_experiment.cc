// dexmpc experiment NAME|FILE: a built-in experiment or an experiment file, with its log, summary and
// plots.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/dexmpc/commands.h"
#include "apps/dexmpc/interrupted.h"
#include "apps/dexmpc/loop_options.h"
#include "apps/dexmpc/plant_options.h"
#include "apps/dexmpc/report_runner.h"
#include "dexmpc/core/progress_line.h"
#include "dexmpc/experiments/experiment_run.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/processes/stop_signal.h"

namespace dexmpc {
namespace {

// Sets `key` of the experiment's event `event` (experiment_file.h's EventSetting).
void AddEventOption(CLI::App* cmd, const char* flag, const char* event, const char* key, const char* help,
                    ScenarioSettings* s) {
  cmd->add_option_function<double>(flag, [=](double v) { s->events.push_back({event, key, v}); }, help);
}

// The push experiment's pushes (its events object-push and arm-push), as sweeps draw them.
void AddPushOptions(CLI::App* cmd, ScenarioSettings* s) {
  AddEventOption(cmd, "--object-push-force", "object-push", "force", "push: force on the object (N)", s);
  AddEventOption(cmd, "--object-push-azimuth", "object-push", "azimuth_deg", "push: its direction, degrees from +x towards +y", s);
  AddEventOption(cmd, "--object-push-elevation", "object-push", "elevation_deg", "push: its direction, degrees above horizontal", s);
  AddEventOption(cmd, "--object-push-time", "object-push", "at", "push: when it starts (s)", s);
  AddEventOption(cmd, "--arm-push-force", "arm-push", "force", "push: force on the arm's shin (N)", s);
  AddEventOption(cmd, "--arm-push-azimuth", "arm-push", "azimuth_deg", "push: its direction, degrees from +x towards +y", s);
  AddEventOption(cmd, "--arm-push-elevation", "arm-push", "elevation_deg", "push: its direction, degrees above horizontal (-90: down)", s);
  AddEventOption(cmd, "--arm-push-time", "arm-push", "at", "push: when it starts (s)", s);
  AddEventOption(cmd, "--arm-push-arm", "arm-push", "arm", "push: which arm", s);
  cmd->add_option_function<double>("--push-length", [s](double v) {
    s->events.push_back({"object-push", "length", v});
    s->events.push_back({"arm-push", "length", v});
  }, "push: how long each push lasts (s)");
}

// --set ID.KEY=VALUE: any event's number.
EventSetting ParseEventSetting(const std::string& text) {
  const size_t dot = text.find('.'), eq = text.find('=');
  double value = 0;
  size_t used = 0;
  try {
    if (dot != std::string::npos && eq != std::string::npos && dot < eq) value = std::stod(text.substr(eq + 1), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (dot == 0 || eq == std::string::npos || dot > eq || eq == dot + 1 || used == 0 || eq + 1 + used != text.size()) {
    throw CLI::ValidationError("--set", "'" + text + "' is not EVENT.KEY=NUMBER (e.g. object-push.force=1.5)");
  }
  return {text.substr(0, dot), text.substr(dot + 1, eq - dot - 1), value};
}

}  // namespace

void AddExperimentCommand(CLI::App& app) {
  struct Options {
    std::string name;
    std::string task;
    std::string log;
    RunOptions run;
    ScenarioSettings scenario;
    bool no_report = false;
    bool check_only = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("experiment", "Run an experiment: " + ScenarioNameList() + ", or an experiment file");
  cmd->add_option("experiment", o->name, "a built-in experiment's name or an experiment file (docs/experiment-format.md)")
      ->required();
  cmd->add_option("--task", o->task, "task file (default: the experiment's, else models/phantom_lift/task.xml)");
  cmd->add_option("--log", o->log, "log directory (default out/NAME)");
  cmd->add_flag("--no-report", o->no_report, "skip the plots");
  cmd->add_flag("--check-only", o->check_only,
                "check the options: make the task, the experiment and the plant, run nothing (the sweep's dry run)");
  AddRunOptions(cmd, kAllRunOptions, &o->run);
  AddPushOptions(cmd, &o->scenario);
  cmd->add_option_function<std::vector<std::string>>("--set", [o](const std::vector<std::string>& all) {
    for (const std::string& text : all) o->scenario.events.push_back(ParseEventSetting(text));
  }, "set a number of an event of the experiment: EVENT.KEY=VALUE (the event's id and its key), repeatable");
  cmd->callback([o] {
    StopSignal stop;  // from here Ctrl-C and SIGTERM end the run between two periods
    std::unique_ptr<Scenario> scenario = MakeScenario(o->name, o->scenario);
    ExperimentRunSettings run;
    run.task = o->task;
    run.plant = o->run.plant;
    run.loop = o->run.loop;
    run.log = o->log.empty() ? "out/" + scenario->name() : o->log;
    run.stop = [&stop] { return stop.requested(); };
    if (o->check_only) {
      run.check_only = true;
      RunExperiment(*scenario, run);
      std::printf("%s: the options are valid\n", scenario->name().c_str());
      return;
    }
    ProgressLine progress(scenario->name(), scenario->duration());
    const ExperimentRunResult r = RunExperiment(*scenario, run, [&](double t) { progress.Update(t); });
    progress.Finish();
    if (r.interrupted) {
      throw Interrupted(stop.signal_number(), scenario->name() + ": interrupted: targets NOT met; the log in " + r.log +
                                                  " ends at the stop (summary.json: \"interrupted\": true)");
    }
    std::printf("%s\n", r.result.text().c_str());
    PrintRealTimeReport(r.real_time, run.loop);
    std::printf("%s: %s; log in %s\n", scenario->name().c_str(), r.result.passed ? "targets met" : "targets NOT met",
                r.log.c_str());
    if (!o->no_report && RunReport(r.log) != 0) throw std::runtime_error("the report failed for " + r.log);
  });
}

}  // namespace dexmpc
