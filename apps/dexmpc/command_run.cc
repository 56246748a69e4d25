// dexmpc run TASK: the closed loop, on the task's world model (or the planning model as the world).
#include <cstdio>
#include <memory>

#include "apps/dexmpc/commands.h"
#include "apps/dexmpc/interrupted.h"
#include "apps/dexmpc/loop_options.h"
#include "apps/dexmpc/plant_options.h"
#include "dexmpc/core/progress_line.h"
#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/video_recorder.h"
#include "dexmpc/processes/stop_signal.h"

namespace dexmpc {

void AddRunCommand(CLI::App& app) {
  struct Options {
    std::string task;
    std::string log = "out/run";
    double duration = 5;
    RunOptions run;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("run", "Run the closed loop and log it");
  cmd->add_option("task", o->task, "task file")->required();
  cmd->add_option("--log", o->log, "log directory");
  cmd->add_option("--duration", o->duration, "simulated seconds")->check(CLI::PositiveNumber);
  AddRunOptions(cmd, kAllRunOptions, &o->run);
  cmd->callback([o] {
    StopSignal stop;  // from here Ctrl-C and SIGTERM end the run between two periods
    const Task task = LoadCalibratedTask(o->task, o->run.plant);
    LoopAgent agent = MakeLoopAgent(task, o->run.loop);
    std::unique_ptr<Plant> plant = MakePlant(task, o->run.plant);
    ClosedLoopSettings loop_settings;
    loop_settings.duration = o->duration;
    loop_settings.log_dir = o->log;
    loop_settings.stop = [&stop] { return stop.requested(); };
    ClosedLoop loop(task, plant.get(), agent.agent.get(), loop_settings);
    std::unique_ptr<VideoRecorder> video;
    if (!o->run.loop.video.empty()) {
      video = std::make_unique<VideoRecorder>(o->run.loop.video, plant->simulation()->world_model(), task);
      loop.SetFrameSink(video.get());
    }
    ProgressLine progress("run", o->duration);
    loop.Run([&](double t, ClosedLoop&) { progress.Update(t); });
    progress.Finish();
    if (video) video->Close();
    if (loop.log()) loop.log()->Close();  // throws naming a file that could not be written
    if (loop.interrupted()) {
      throw Interrupted(stop.signal_number(), "run: interrupted at " + std::to_string(loop.plant()->time()) +
                                                  " s; the log in " + o->log + " ends there");
    }
    const RunSample& last = loop.samples().back();
    std::printf("ran %s for %.2f s: %zu plans; object at %.4f %.4f %.4f; log in %s\n", o->task.c_str(),
                o->duration, loop.updates().size(), last.truth.object_pos[0], last.truth.object_pos[1],
                last.truth.object_pos[2], o->log.c_str());
    PrintRealTimeReport(loop.real_time_report(), o->run.loop);
  });
}

}  // namespace dexmpc
