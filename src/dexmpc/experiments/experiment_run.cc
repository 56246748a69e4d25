#include "dexmpc/experiments/experiment_run.h"

#include <cmath>
#include <memory>

#include "dexmpc/core/data_directory.h"
#include "dexmpc/experiments/video_recorder.h"

namespace dexmpc {

ExperimentRunSettings ResolveExperimentSettings(const Scenario& scenario, ExperimentRunSettings s) {
  const ExperimentSetup setup = scenario.setup();
  if (s.task.empty()) s.task = setup.task.empty() ? DataPath("models/phantom_lift/task.xml") : setup.task;
  if (s.plant.world.empty()) s.plant.world = setup.world;
  if (!s.loop.mode) s.loop.mode = setup.mode;
  if (std::isnan(s.loop.latency)) s.loop.latency = setup.planner_latency;
  return s;
}

ExperimentRunResult RunExperiment(Scenario& scenario, const ExperimentRunSettings& given,
                                  const std::function<void(double)>& each_period) {
  ExperimentRunSettings s = ResolveExperimentSettings(scenario, given);
  if (s.check_only) {  // nothing written: no log, no video
    s.log.clear();
    s.loop.video.clear();
  }
  const Task task = LoadCalibratedTask(s.task, s.plant);
  LoopAgent agent = MakeLoopAgent(task, s.loop);
  std::unique_ptr<Plant> plant = MakePlant(task, s.plant);
  ClosedLoopSettings loop_settings;
  loop_settings.duration = scenario.duration();
  loop_settings.log_dir = s.log;
  loop_settings.stop = s.stop;
  ClosedLoop loop(task, plant.get(), agent.agent.get(), loop_settings);
  std::unique_ptr<VideoRecorder> video;
  if (!s.loop.video.empty()) {
    video = std::make_unique<VideoRecorder>(s.loop.video, plant->simulation()->world_model(), task);
    loop.SetFrameSink(video.get());
  }
  if (s.check_only) return {};
  loop.Run([&](double t, ClosedLoop& l) {
    scenario.Script(t, l);
    if (each_period) each_period(t);
  });
  ExperimentRunResult out;
  out.result = scenario.Summarize(loop);
  out.interrupted = loop.interrupted();
  if (out.interrupted) {
    // figures of a part of the run: no target is met by a run that did not finish
    out.result.figures["interrupted"] = true;
    out.result.figures["passed"] = false;
    out.result.passed = false;
  }
  out.real_time = loop.real_time_report();
  out.log = s.log;
  if (loop.log()) {
    loop.log()->Close();  // a report reads the files; a file that could not be written throws
    loop.log()->WriteSummary(out.result.figures.dump(2));
  }
  if (video) video->Close();
  return out;
}

}  // namespace dexmpc
