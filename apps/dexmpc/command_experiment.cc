// dexmpc experiment NAME: one of the paper's experiments, with its log, summary and plots.
#include <cstdio>
#include <memory>

#include "apps/dexmpc/commands.h"
#include "dexmpc/experiments/video_recorder.h"
#include "apps/dexmpc/report_runner.h"
#include "apps/dexmpc/plant_factory.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {

void AddExperimentCommand(CLI::App& app) {
  struct Options {
    std::string name;
    std::string task = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
    std::string log;
    PlantOptions plant;
    double latency = 0.02;
    int threads = 2;
    int iterations = 0;
    std::string video;
    bool no_report = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("experiment", "Run an experiment: lift-drop, track, move-bases, push");
  cmd->add_option("name", o->name, "experiment")->required()->check(CLI::IsMember(ScenarioNames()));
  cmd->add_option("--task", o->task, "task file");
  cmd->add_option("--log", o->log, "log directory (default out/NAME)");
  cmd->add_option("--latency", o->latency, "lockstep: seconds from a plan's state to its use")->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", o->threads, "planner threads")->check(CLI::PositiveNumber);
  cmd->add_option("--video", o->video, "write an mp4 of the world with the plan's trace (needs a display: xvfb-run)");
  cmd->add_option("--iterations", o->iterations, "iLQG iterations per update (default: the task's)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-report", o->no_report, "skip the plots");
  AddPlantOptions(cmd, &o->plant);
  cmd->callback([o] {
    const std::string log = o->log.empty() ? "out/" + o->name : o->log;
    const Task task = LoadTask(o->task);
    std::unique_ptr<Scenario> scenario = MakeScenario(o->name);
    IlqgSettings planner_settings = ReadIlqgSettings(task.model.get(), task.path);
    if (o->iterations > 0) planner_settings.iterations = o->iterations;
    IlqgPlanner planner(task, planner_settings, o->threads);
    AgentSettings agent_settings;
    agent_settings.latency = o->latency;
    Agent agent(&planner, agent_settings);
    std::unique_ptr<Plant> plant = MakePlant(task, o->plant);
    ClosedLoopSettings settings;
    settings.duration = scenario->duration();
    settings.log_dir = log;
    ClosedLoop loop(task, plant.get(), &agent, settings);
    std::unique_ptr<VideoRecorder> video;
    if (!o->video.empty()) {
      video = std::make_unique<VideoRecorder>(o->video, plant->world_model(), task.model.get());
      loop.SetFrameSink(video.get());
    }
    loop.Run([&](double t, ClosedLoop& l) { scenario->Script(t, l); });
    const ScenarioResult result = scenario->Summarize(loop);
    loop.log()->WriteSummary(result.json);
    loop.log()->Close();  // the report reads the files
    if (video) video->Close();
    std::printf("%s\n", result.json.c_str());
    std::printf("%s: %s; log in %s\n", o->name.c_str(), result.passed ? "targets met" : "targets NOT met", log.c_str());
    if (!o->no_report && RunReport(log) != 0) throw std::runtime_error("the report failed for " + log);
  });
}

}  // namespace dexmpc
