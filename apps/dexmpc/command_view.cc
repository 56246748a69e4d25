// dexmpc view TASK: a live window of the running closed loop.
#include <cstdio>
#include <memory>

#include "apps/dexmpc/commands.h"
#include "apps/dexmpc/plant_options.h"
#include "dexmpc/experiments/loop_viewer_source.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/render/viewer.h"

namespace dexmpc {

void AddViewCommand(CLI::App& app) {
  struct Options {
    std::string task;
    RunOptions run;  // its loop: latency and threads alone
    double duration = 3600;
    ViewerSettings viewer;
  };
  auto o = std::make_shared<Options>();
  o->run.loop.latency = 0.02;
  auto* cmd = app.add_subcommand("view", "A live window of the closed loop (keys: space, right, backspace, arrows, page up/down, escape)");
  cmd->add_option("task", o->task, "task file")->required();
  cmd->add_option("--duration", o->duration, "simulated seconds before the loop stops");
  cmd->add_option("--frames", o->viewer.max_frames, "quit after N frames (0: when closed)");
  cmd->add_option("--screenshot", o->viewer.screenshot, "PNG of the last frame on quitting");
  cmd->add_flag("--paused", o->viewer.start_paused, "start paused");
  AddRunOptions(cmd, {"latency", "threads"}, &o->run);
  AddRunOptions(cmd, kPlantOptions | kWorldOptions | kControllerOptions, &o->run);
  cmd->callback([o] {
    const Task task = LoadCalibratedTask(o->task, o->run.plant);
    const IlqgSettings settings = ReadIlqgSettings(task.model.get(), task.path);
    auto make = [&]() {
      LoopParts parts;
      parts.plant = MakePlant(task, o->run.plant);
      parts.planner = std::make_unique<IlqgPlanner>(task, settings, o->run.loop.threads);
      AgentSettings agent_settings;
      agent_settings.latency = o->run.loop.latency;
      parts.agent = std::make_unique<Agent>(parts.planner.get(), agent_settings);
      ClosedLoopSettings loop_settings;
      loop_settings.duration = o->duration;
      parts.loop = std::make_unique<ClosedLoop>(task, parts.plant.get(), parts.agent.get(), loop_settings);
      return parts;
    };
    LoopViewerSource source(make, task);
    Viewer viewer(&source, o->viewer);
    const int frames = viewer.Run();
    std::printf("viewer: %d frames, %.2f s simulated\n", frames, source.data()->time);
  });
}

}  // namespace dexmpc
