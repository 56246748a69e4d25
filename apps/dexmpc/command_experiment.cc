// dexmpc experiment NAME: one of the paper's experiments, with its log, summary and plots.
#include <cstdio>
#include <memory>

#include "apps/dexmpc/commands.h"
#include "apps/dexmpc/loop_options.h"
#include "apps/dexmpc/plant_options.h"
#include "apps/dexmpc/report_runner.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/experiments/video_recorder.h"

namespace dexmpc {
namespace {

void AddPushOptions(CLI::App* cmd, PushSettings* p) {
  cmd->add_option("--object-push-force", p->object_force, "push: force on the object (N)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--object-push-azimuth", p->object_azimuth_deg, "push: its direction, degrees from +x towards +y");
  cmd->add_option("--object-push-elevation", p->object_elevation_deg, "push: its direction, degrees above horizontal");
  cmd->add_option("--object-push-time", p->object_time, "push: when it starts (s)");
  cmd->add_option("--arm-push-force", p->arm_force, "push: force on the arm's shin (N)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--arm-push-azimuth", p->arm_azimuth_deg, "push: its direction, degrees from +x towards +y");
  cmd->add_option("--arm-push-elevation", p->arm_elevation_deg, "push: its direction, degrees above horizontal (-90: down)");
  cmd->add_option("--arm-push-time", p->arm_time, "push: when it starts (s)");
  cmd->add_option("--arm-push-arm", p->arm, "push: which arm")->check(CLI::NonNegativeNumber);
  cmd->add_option("--push-length", p->length, "push: how long each push lasts (s)")->check(CLI::PositiveNumber);
}

}  // namespace

void AddExperimentCommand(CLI::App& app) {
  struct Options {
    std::string name;
    std::string task = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
    std::string log;
    LoopOptions loop;
    PlantOptions plant;
    ScenarioSettings scenario;
    bool no_report = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("experiment", "Run an experiment: lift-drop, track, move-bases, push");
  cmd->add_option("name", o->name, "experiment")->required()->check(CLI::IsMember(ScenarioNames()));
  cmd->add_option("--task", o->task, "task file");
  cmd->add_option("--log", o->log, "log directory (default out/NAME)");
  cmd->add_flag("--no-report", o->no_report, "skip the plots");
  AddLoopOptions(cmd, &o->loop);
  AddPlantOptions(cmd, &o->plant);
  AddPushOptions(cmd, &o->scenario.push);
  cmd->callback([o] {
    const std::string log = o->log.empty() ? "out/" + o->name : o->log;
    const Task task = LoadCalibratedTask(o->task, o->plant);
    std::unique_ptr<Scenario> scenario = MakeScenario(o->name, o->scenario);
    LoopAgent agent = MakeLoopAgent(task, o->loop);
    std::unique_ptr<Plant> plant = MakePlant(task, o->plant);
    ClosedLoopSettings settings;
    settings.duration = scenario->duration();
    settings.log_dir = log;
    ClosedLoop loop(task, plant.get(), agent.agent.get(), settings);
    std::unique_ptr<VideoRecorder> video;
    if (!o->loop.video.empty()) {
      video = std::make_unique<VideoRecorder>(o->loop.video, plant->simulation()->world_model(), task.model.get());
      loop.SetFrameSink(video.get());
    }
    loop.Run([&](double t, ClosedLoop& l) { scenario->Script(t, l); });
    const ScenarioResult result = scenario->Summarize(loop);
    loop.log()->WriteSummary(result.figures.dump(2));
    loop.log()->Close();  // the report reads the files
    if (video) video->Close();
    std::printf("%s\n", result.text().c_str());
    PrintRealTimeReport(loop);
    std::printf("%s: %s; log in %s\n", o->name.c_str(), result.passed ? "targets met" : "targets NOT met", log.c_str());
    if (!o->no_report && RunReport(log) != 0) throw std::runtime_error("the report failed for " + log);
  });
}

}  // namespace dexmpc
