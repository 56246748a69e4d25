// Kinematic calibration's speed: recording a one-minute exploration run on the simulated platform
// (lockstep) and fitting four arms on its 240 Hz motion capture. The target: the fit in
// under 5 s on this machine.
//   build/release/calibration_bench
#include <benchmark/benchmark.h>

#include "dexmpc/calibration/kinematic_fit.h"
#include "dexmpc/experiments/calibration_run.h"

namespace dexmpc {
namespace {

const std::string kTask = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

const Task& LiftTask() {
  static const Task task = LoadTask(kTask);
  return task;
}

const CalibrationRun& Run() {
  static const CalibrationRun run = RecordCalibrationRun(LiftTask(), LiftTask().world_path, {});
  return run;
}

void BM_RecordExplorationRun(benchmark::State& bench) {
  for (auto _ : bench) benchmark::DoNotOptimize(RecordCalibrationRun(LiftTask(), LiftTask().world_path, {}));
}
BENCHMARK(BM_RecordExplorationRun)->Unit(benchmark::kSecond)->Iterations(1);

void BM_FitFourArms(benchmark::State& bench) {
  const std::vector<ArmCalibration> nominal = NominalCalibrations(LiftTask().platform.arms());
  const CalibrationRun& run = Run();
  KinematicCalibration c;
  for (auto _ : bench) c = FitKinematics(LiftTask().model.get(), LiftTask().platform, run.log, nominal);
  bench.counters["frames"] = static_cast<double>(run.log.frames.size());
  bench.counters["iterations"] = c.iterations;
}
BENCHMARK(BM_FitFourArms)->Unit(benchmark::kSecond)->Iterations(3)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace
}  // namespace dexmpc

BENCHMARK_MAIN();
