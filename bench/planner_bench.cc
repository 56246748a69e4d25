// The planner's speed on the lift task, as the agent runs it, against a fixed yardstick.
//
//   build/release/planner_bench --benchmark_filter=RecedingHorizon   # the headline: ref_fd_ratio
//   build/release/planner_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//   build/release/planner_bench --record-lift=bench/reference/lift_states.csv   # re-record the lift
//
// BM_RecedingHorizon/threads:T replays the recorded lift (bench/lift_replay.h): the planner gets
// each recorded state in turn and iterates from it, warm-started from its previous plan, as in
// the agent's lockstep loop; the first second is warm-up, the remaining 11 s (550 updates) are
// timed. Its counters are the median and p95 iteration (ms), the median per phase, and
// ref_fd_ratio: the median over one mjd_transitionFD of the frozen reference model
// (bench/reference/lift_task.xml at its keyframe "bench", with MuJoCo's own collision functions)
// measured before and every 50 updates during the case (the median of those), so machine speed
// cancels and a cheaper planning model counts as a gain. BM_ConvergedIteration/threads:T times
// the iteration converged at one fixed state, as a planner is timed side by side with another
// (docs/performance.md, "The peer"). Every case but the yardstick runs with
// the sphere-cylinder collision of dexmpc's runs (the exact one: LoadTask's and RobotPlant's default).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "bench/lift_replay.h"
#include "dexmpc/agent/agent.h"
#include "dexmpc/core/sphere_cylinder_collision.h"
#include "dexmpc/core/state.h"
#include "dexmpc/core/timer.h"
#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/metrics.h"
#include "dexmpc/experiments/robot_plant.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/planners/state_recording.h"

namespace dexmpc {
namespace {

const std::string kSource = DEXMPC_SOURCE_DIR;
const std::string kTask = kSource + "/models/phantom_lift/task.xml";
const std::string kReferenceModel = kSource + "/bench/reference/lift_task.xml";
const std::string kLiftStates = kSource + "/bench/reference/lift_states.csv";
constexpr double kWarmUpSeconds = 1.0;

struct LiftFixture {
  LiftFixture() : task(LoadTask(kTask)), states(ReadPlannerStates(task.model.get(), kLiftStates)) {
    // the bench state of the step and derivative cases: the object held, 1.5 s into the lift
    held = *std::find_if(states.begin(), states.end(), [](const PlannerState& s) { return s.time >= 1.5; });
  }
  Task task;
  std::vector<PlannerState> states;
  PlannerState held;
};

LiftFixture& Fixture() {
  static LiftFixture fixture;
  return fixture;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * v.size()))];
}

// Times mjd_transitionFD as the planner calls it (forward differences, the task's epsilon, sensor
// derivatives included) on m and d's current state: the median of `calls`, in ms. Like the
// planner's (whose warm start comes from its rollout), the constraint solver is warm-started
// from the state's own accelerations (one mj_forward first): from a cold start each of the
// ~40 nudges would iterate the solver from zero, which triples the cost at a grasp.
double TimeTransitionFD(const mjModel* m, mjData* d, double epsilon, int calls) {
  const int nx = TangentDim(m);
  std::vector<double> A(nx * nx), B(nx * m->nu), C(m->nsensordata * nx), D(m->nsensordata * m->nu);
  std::vector<double> state(StateDim(m));
  GetState(m, d, state.data());
  mj_forward(m, d);
  mju_copy(d->qacc_warmstart, d->qacc, m->nv);
  std::vector<double> times;
  for (int i = 0; i < calls; ++i) {
    SetState(m, d, state.data());
    Stopwatch watch;
    mjd_transitionFD(m, d, epsilon, 0, A.data(), B.data(), C.data(), D.data());
    times.push_back(watch.ElapsedMs());
  }
  return Median(times);
}

// The yardstick: one forward-difference mjd_transitionFD of the frozen reference model at its
// bench keyframe, with MuJoCo's own sphere-cylinder collision (libccd MPR), in ms.
class Yardstick {
 public:
  Yardstick()
      : m_(LoadModel(kReferenceModel, SphereCylinderCollider::kMuJoCo)),
        settings_(ReadIlqgSettings(m_.get(), kReferenceModel)) {
    m_->opt.mpr_tolerance = settings_.mpr_tolerance;
    d_ = MakeData(m_.get());
    key_ = RequireId(m_.get(), mjOBJ_KEY, "bench", kReferenceModel);
  }
  // The median of `calls`.
  double Time(int calls) {
    mj_resetDataKeyframe(m_.get(), d_.get(), key_);
    return TimeTransitionFD(m_.get(), d_.get(), settings_.fd_epsilon, calls);
  }

 private:
  ModelPtr m_;
  IlqgSettings settings_;
  DataPtr d_;
  int key_ = -1;
};

double ReferenceTransitionFD() {
  static Yardstick yardstick;
  return yardstick.Time(101);
}

void BM_ReferenceTransitionFD(benchmark::State& bench) {
  for (auto _ : bench) bench.SetIterationTime(ReferenceTransitionFD() * 1e-3);
}
BENCHMARK(BM_ReferenceTransitionFD)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(3);

// A planning-model copy as the planner makes it, at the held state.
struct PlanningCopy {
  explicit PlanningCopy(const LiftFixture& f) : m(CopyModel(f.task.model.get())) {
    settings = ReadIlqgSettings(m.get(), f.task.path);
    if (settings.mpr_tolerance > 0) m->opt.mpr_tolerance = settings.mpr_tolerance;
    d = MakeData(m.get());
    SetState(m.get(), d.get(), f.held.state.data());
    f.held.ApplyMocap(d.get());
  }
  ModelPtr m;
  DataPtr d;
  IlqgSettings settings;
};

void BM_MjStep(benchmark::State& bench) {
  const LiftFixture& f = Fixture();
  PlanningCopy p(f);
  for (auto _ : bench) {
    SetState(p.m.get(), p.d.get(), f.held.state.data());
    mj_step(p.m.get(), p.d.get());
  }
  bench.counters["contacts"] = p.d->ncon;
}
BENCHMARK(BM_MjStep)->Unit(benchmark::kMicrosecond);

void BM_TransitionFD(benchmark::State& bench) {
  const LiftFixture& f = Fixture();
  PlanningCopy p(f);
  for (auto _ : bench) bench.SetIterationTime(TimeTransitionFD(p.m.get(), p.d.get(), p.settings.fd_epsilon, 1) * 1e-3);
}
BENCHMARK(BM_TransitionFD)->Unit(benchmark::kMillisecond)->UseManualTime();

// One benchmark iteration = one planner update of the replayed lift (one Iterate() per update at
// the task's settings).
void BM_RecedingHorizon(benchmark::State& bench) {
  const LiftFixture& f = Fixture();
  const int threads = static_cast<int>(bench.range(0));
  // the yardstick, measured again every 50 updates (untimed): the VM's speed drifts within a case
  Yardstick yardstick;
  std::vector<double> reference{yardstick.Time(51)};
  IlqgPlanner planner(f.task, ReadIlqgSettings(f.task.model.get(), f.task.path), threads);
  const double t0 = f.states.front().time;
  size_t next = 0;
  for (; next < f.states.size() && f.states[next].time < t0 + kWarmUpSeconds; ++next) {
    planner.SetState(f.states[next]);
    planner.Iterate();
  }
  const size_t timed = f.states.size() - next;
  if (timed < static_cast<size_t>(bench.max_iterations)) {
    bench.SkipWithError("the recording has fewer timed updates than the case's iterations");
    return;
  }
  std::vector<double> total, rollout, derivatives, backward, forward;
  for (std::vector<double>* v : {&total, &rollout, &derivatives, &backward, &forward}) v->reserve(timed);
  for (auto _ : bench) {
    planner.SetState(f.states[next++]);
    Stopwatch watch;
    const IterationReport r = planner.Iterate();
    const double ms = watch.ElapsedMs();
    bench.SetIterationTime(ms * 1e-3);
    total.push_back(ms);
    rollout.push_back(r.times.rollout);
    derivatives.push_back(r.times.derivatives);
    backward.push_back(r.times.backward);
    forward.push_back(r.times.forward);
    if (total.size() % 50 == 0) reference.push_back(yardstick.Time(11));
  }
  const double reference_ms = Median(reference);
  bench.counters["median_ms"] = Median(total);
  bench.counters["p95_ms"] = Percentile(total, 0.95);
  bench.counters["rollout_ms"] = Median(rollout);
  bench.counters["derivatives_ms"] = Median(derivatives);
  bench.counters["backward_ms"] = Median(backward);
  bench.counters["forward_ms"] = Median(forward);
  bench.counters["ref_fd_ms"] = reference_ms;
  bench.counters["ref_fd_ratio"] = Median(total) / reference_ms;
}
// the timed updates: the recording's 12 s less the warm-up, at one update per 20 ms
BENCHMARK(BM_RecedingHorizon)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(550)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();

// The mean time of one mj_step of the planning copy from its held state, in microseconds.
double TimeStepUs(PlanningCopy& p, const PlannerState& held, int steps) {
  std::vector<double> times;
  for (int i = 0; i < steps; ++i) {
    SetState(p.m.get(), p.d.get(), held.state.data());
    Stopwatch watch;
    mj_step(p.m.get(), p.d.get());
    times.push_back(watch.ElapsedMs() * 1e3);
  }
  return Median(times);
}

// One iteration converged at one fixed state, timed as MuJoCo MPC's planner is timed side by
// side with this one: the planner replays the recorded lift up to the held state (1.5 s), then
// iterates from that state again and again with the clock standing still, so each warm start is
// its own last plan unshifted; 50 such iterations are untimed, the next 200 timed. Both planners
// warm, the task's cost and settings. Counters: the median and p95 iteration (ms), ref_fd_ratio
// as BM_RecedingHorizon's, and, measured in the same case on the planning copy at that state,
// one mj_step (step_us) and one mjd_transitionFD (transition_fd_ms): the engine's own speed,
// which a comparison with another build of MuJoCo must divide out.
void BM_ConvergedIteration(benchmark::State& bench) {
  const LiftFixture& f = Fixture();
  const int threads = static_cast<int>(bench.range(0));
  Yardstick yardstick;
  std::vector<double> reference{yardstick.Time(51)};
  IlqgPlanner planner(f.task, ReadIlqgSettings(f.task.model.get(), f.task.path), threads);
  for (const PlannerState& s : f.states) {
    if (s.time >= f.held.time) break;
    planner.SetState(s);
    planner.Iterate();
  }
  planner.SetState(f.held);
  for (int i = 0; i < 50; ++i) planner.Iterate();
  std::vector<double> total;
  std::vector<double> rollouts;
  for (auto _ : bench) {
    Stopwatch watch;
    const IterationReport r = planner.Iterate();
    const double ms = watch.ElapsedMs();
    bench.SetIterationTime(ms * 1e-3);
    total.push_back(ms);
    rollouts.push_back(r.line_search_rollouts);
    if (total.size() % 50 == 0) reference.push_back(yardstick.Time(11));
  }
  PlanningCopy p(f);
  const double reference_ms = Median(reference);
  bench.counters["median_ms"] = Median(total);
  bench.counters["p95_ms"] = Percentile(total, 0.95);
  bench.counters["line_search_rollouts"] = Median(rollouts);
  bench.counters["ref_fd_ms"] = reference_ms;
  bench.counters["ref_fd_ratio"] = Median(total) / reference_ms;
  bench.counters["step_us"] = TimeStepUs(p, f.held, 201);
  bench.counters["transition_fd_ms"] = TimeTransitionFD(p.m.get(), p.d.get(), p.settings.fd_epsilon, 51);
}
BENCHMARK(BM_ConvergedIteration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(200)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();

// The closed loop in real time, as `dexmpc run TASK --mode realtime --threads T` runs it: the
// world model, the simulated Phantoms with their PD loop and the estimator on the calling thread,
// the planner on T threads, 5 s of a lift. Counters: planner updates per wall second, how far the
// world trailed the wall clock (mean and max, ms), and the hold error over the last 3 s (mm).
void BM_RealTimeLoop(benchmark::State& bench) {
  const LiftFixture& f = Fixture();
  const int threads = static_cast<int>(bench.range(0));
  RealTimeReport report;
  double hold_rms_mm = 0;
  for (auto _ : bench) {
    IlqgPlanner planner(f.task, ReadIlqgSettings(f.task.model.get(), f.task.path), threads);
    AgentSettings agent_settings;
    agent_settings.mode = AgentMode::kRealTime;
    agent_settings.min_period = bench.range(1) * 1e-3;
    Agent agent(&planner, agent_settings);
    RobotPlant plant(f.task, f.task.world_path, ExactlyCalibratedRobot());
    ClosedLoopSettings settings;
    settings.duration = 5;
    ClosedLoop loop(f.task, &plant, &agent, settings);
    loop.Run(nullptr);
    report = loop.real_time_report();
    bench.SetIterationTime(report.wall_seconds);
    double rms, max;
    WindowStats(loop.samples(), 2.0, settings.duration + 1.0,
                [](const RunSample& s) { return std::hypot(PlanarError(s), HeightError(s)); }, &rms, &max);
    hold_rms_mm = 1e3 * rms;
  }
  bench.counters["updates_per_s"] = report.updates_per_second;
  bench.counters["lag_mean_ms"] = report.mean_lag_ms;
  bench.counters["lag_max_ms"] = report.max_lag_ms;
  bench.counters["hold_rms_mm"] = hold_rms_mm;
}
// min_period_ms 0: the planner's own rate; 20: capped as `dexmpc run` caps it (--min-plan-period)
BENCHMARK(BM_RealTimeLoop)
    ->ArgNames({"threads", "min_period_ms"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 20})
    ->Args({2, 20})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseManualTime();

}  // namespace
}  // namespace dexmpc

int main(int argc, char** argv) {
  constexpr char kRecord[] = "--record-lift=";
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], kRecord, std::strlen(kRecord)) == 0) {
      const dexmpc::Task task = dexmpc::LoadTask(dexmpc::kTask);
      dexmpc::RecordLiftStates(task, argv[i] + std::strlen(kRecord));
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
