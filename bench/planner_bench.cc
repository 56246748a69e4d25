// The planner's speed on the lift task at N = 30, read against its floor: one mj_step and one
// mjd_transitionFD measured in the same run, from the same state (fingers on the object).
//
//   build/release/planner_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "dexmpc/agent/agent.h"
#include "dexmpc/core/state.h"
#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/torque_plant.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"

namespace dexmpc {
namespace {

// The lift task and a state 1.5 s into a lockstep lift: the object held in the fingers.
struct LiftFixture {
  LiftFixture() : task(LoadTask(std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml")) {
    IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 2);
    Agent agent(&planner, AgentSettings{});
    TorquePlant plant(task);
    ClosedLoopSettings settings;
    settings.duration = 1.5;
    ClosedLoop loop(task, &plant, &agent, settings);
    loop.Run(nullptr);
    state.Allocate(task.model.get());
    plant.Observe(&state);
    mju_copy(state.mocap_pos.data(), plant.data()->mocap_pos, 3 * task.model->nmocap);
  }
  Task task;
  PlannerState state;
};

LiftFixture& Fixture() {
  static LiftFixture fixture;
  return fixture;
}

void BM_MjStep(benchmark::State& bench) {
  LiftFixture& f = Fixture();
  const mjModel* m = f.task.model.get();
  DataPtr d = MakeData(m);
  for (auto _ : bench) {
    SetState(m, d.get(), f.state.state.data());
    f.state.ApplyMocap(d.get());
    mj_step(m, d.get());
  }
  bench.counters["contacts"] = d->ncon;
}
BENCHMARK(BM_MjStep)->Unit(benchmark::kMicrosecond);

void BM_TransitionFD(benchmark::State& bench) {
  LiftFixture& f = Fixture();
  ModelPtr m = CopyModel(f.task.model.get());
  m->opt.mpr_tolerance = ReadIlqgSettings(m.get(), f.task.path).mpr_tolerance;
  DataPtr d = MakeData(m.get());
  const int nx = TangentDim(m.get());
  std::vector<double> A(nx * nx), B(nx * m->nu), C(m->nsensordata * nx), D(m->nsensordata * m->nu);
  SetState(m.get(), d.get(), f.state.state.data());
  f.state.ApplyMocap(d.get());
  for (auto _ : bench) {
    mjd_transitionFD(m.get(), d.get(), 1e-6, 0, A.data(), B.data(), C.data(), D.data());
  }
}
BENCHMARK(BM_TransitionFD)->Unit(benchmark::kMillisecond);

// One receding-horizon iteration (warm start from the previous plan) per benchmark iteration.
void BM_IlqgIteration(benchmark::State& bench) {
  LiftFixture& f = Fixture();
  const int threads = static_cast<int>(bench.range(0));
  IlqgSettings settings = ReadIlqgSettings(f.task.model.get(), f.task.path);
  settings.derivative_skip = static_cast<int>(bench.range(1));
  IlqgPlanner planner(f.task, settings, threads);
  planner.SetState(f.state);
  for (int i = 0; i < 3; ++i) planner.Iterate();
  PlannerTimes sum;
  int n = 0;
  for (auto _ : bench) {
    const IterationReport r = planner.Iterate();
    sum.rollout += r.times.rollout;
    sum.derivatives += r.times.derivatives;
    sum.backward += r.times.backward;
    sum.forward += r.times.forward;
    sum.total += r.times.total;
    ++n;
  }
  bench.counters["rollout_ms"] = sum.rollout / n;
  bench.counters["derivatives_ms"] = sum.derivatives / n;
  bench.counters["backward_ms"] = sum.backward / n;
  bench.counters["forward_ms"] = sum.forward / n;
  bench.counters["total_ms"] = sum.total / n;
}
// arguments: threads, derivative_skip
BENCHMARK(BM_IlqgIteration)
    ->ArgNames({"threads", "skip"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({2, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace dexmpc

BENCHMARK_MAIN();
