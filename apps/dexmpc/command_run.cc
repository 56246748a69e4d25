// dexmpc run TASK: the closed loop, on the task's world model (or the planning model as the world).
#include <cstdio>
#include <memory>

#include "apps/dexmpc/commands.h"
#include "dexmpc/experiments/video_recorder.h"
#include "dexmpc/experiments/closed_loop.h"
#include "apps/dexmpc/plant_factory.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {

void AddRunCommand(CLI::App& app) {
  struct Options {
    std::string task;
    std::string log = "out/run";
    double duration = 5;
    double latency = 0.02;
    std::string mode = "lockstep";
    int threads = 2;
    int iterations = 0;
    std::string video;
    PlantOptions plant;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("run", "Run the closed loop and log it");
  cmd->add_option("task", o->task, "task file")->required();
  cmd->add_option("--log", o->log, "log directory");
  cmd->add_option("--duration", o->duration, "simulated seconds")->check(CLI::PositiveNumber);
  cmd->add_option("--latency", o->latency, "lockstep: seconds from a plan's state to its use")->check(CLI::NonNegativeNumber);
  cmd->add_option("--mode", o->mode, "lockstep or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  cmd->add_option("--threads", o->threads, "planner threads")->check(CLI::PositiveNumber);
  cmd->add_option("--video", o->video, "write an mp4 of the world with the plan's trace (needs a display: xvfb-run)");
  cmd->add_option("--iterations", o->iterations, "iLQG iterations per update (default: the task's)")->check(CLI::NonNegativeNumber);
  AddPlantOptions(cmd, &o->plant);
  cmd->callback([o] {
    const Task task = LoadTask(o->task);
    IlqgSettings settings = ReadIlqgSettings(task.model.get(), task.path);
    if (o->iterations > 0) settings.iterations = o->iterations;
    IlqgPlanner planner(task, settings, o->threads);
    AgentSettings agent_settings;
    agent_settings.mode = o->mode == "realtime" ? AgentMode::kRealTime : AgentMode::kLockstep;
    agent_settings.latency = o->latency;
    Agent agent(&planner, agent_settings);
    std::unique_ptr<Plant> plant = MakePlant(task, o->plant);
    ClosedLoopSettings loop_settings;
    loop_settings.duration = o->duration;
    loop_settings.log_dir = o->log;
    ClosedLoop loop(task, plant.get(), &agent, loop_settings);
    std::unique_ptr<VideoRecorder> video;
    if (!o->video.empty()) {
      video = std::make_unique<VideoRecorder>(o->video, plant->world_model(), task.model.get());
      loop.SetFrameSink(video.get());
    }
    loop.Run(nullptr);
    if (video) video->Close();
    const RunSample& last = loop.samples().back();
    std::printf("ran %s for %.2f s: %zu plans; object at %.4f %.4f %.4f; log in %s\n", o->task.c_str(),
                o->duration, loop.updates().size(), last.truth.object_pos[0], last.truth.object_pos[1],
                last.truth.object_pos[2], o->log.c_str());
    if (agent_settings.mode == AgentMode::kRealTime) {
      const RealTimeReport& rt = loop.real_time_report();
      std::printf("real time: %.1f planner updates per second; the world trailed the wall clock by %.2f ms on "
                  "average, %.2f ms at most\n",
                  rt.updates_per_second, rt.mean_lag_ms, rt.max_lag_ms);
    }
  });
}

}  // namespace dexmpc
