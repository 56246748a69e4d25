/// \file
/// The closed loop: plant -> agent (planner) -> plant, with a script of target changes and events,
/// a log, and in-memory samples for metrics.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dexmpc/agent/agent.h"
#include "dexmpc/experiments/plant.h"
#include "dexmpc/experiments/run_log.h"
#include "dexmpc/task/cost_evaluator.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

struct ClosedLoopSettings {
  double duration = 5;       ///< simulated seconds
  double log_period = 0.01;  ///< seconds between samples (run.csv rows)
  std::string log_dir;       ///< empty: no files, samples only
  bool log_plans = true;     ///< write every published plan to plans.csv
  /// Polled before every control period of Run (may be empty): true ends the run there, early
  /// (interrupted()), as a signal asks.
  std::function<bool()> stop;
};

class ClosedLoop;
/// Called once per control period before the plant steps; may change targets, push, etc.
using Script = std::function<void(double time, ClosedLoop& loop)>;

/// Receives the world at a fixed rate of simulated time (for videos).
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual double frame_period() const = 0;
  virtual void Frame(const mjData* world, const Policy* policy, const double target[3]) = 0;
};

/// How a real-time run kept up with the wall clock.
struct RealTimeReport {
  double wall_seconds = 0;        ///< from Begin to End
  double updates_per_second = 0;  ///< planner updates published per wall second
  double mean_lag_ms = 0;         ///< how far the world's time trailed the wall clock after each step
  double max_lag_ms = 0;
};

class ClosedLoop {
 public:
  /// Borrows the task, plant and agent for its lifetime.
  ClosedLoop(const Task& task, Plant* plant, Agent* agent, ClosedLoopSettings settings);

  /// Runs for settings.duration, or until settings.stop asks; lockstep or real time as the agent
  /// is set up.
  void Run(const Script& script);
  /// Run ended before settings.duration because settings.stop asked.
  bool interrupted() const { return interrupted_; }

  /// The same run in pieces (for the viewer): Begin, then Step until done(), then End.
  void Begin();
  void Step(const Script& script);
  void End();
  bool done() const;

  /// Frames of the world go to sink (not owned) at its frame period (a simulated world's only);
  /// nullptr: none.
  void SetFrameSink(FrameSink* sink) { sink_ = sink; }
  /// The newest plan in force (nullptr before the first).
  const Policy* policy() const { return policy_; }

  /// The target position of the task's mocap body "target" (planner and world display) and, for a
  /// target that moves on a known path, its velocity there: the planner moves the target along it
  /// over its horizon (PlannerState::mocap_vel). nullptr: the target stands still.
  void SetTarget(const double pos[3], const double vel[3] = nullptr);
  const double* target() const { return target_; }
  const double* target_velocity() const { return target_vel_; }
  /// The target's yaw (rad, about the vertical, from the task's target orientation) and, for a
  /// target that turns on a known schedule, its rate (rad/s): the planner turns the target at it
  /// over its horizon (PlannerState::mocap_angvel).
  void SetTargetYaw(double yaw, double yaw_rate = 0);
  double target_yaw() const { return target_yaw_; }
  double target_yaw_rate() const { return target_yaw_rate_; }
  /// The target's orientation (w x y z): the task's turned by target_yaw() about the vertical.
  const double* target_quat() const { return target_quat_; }
  /// The state the planner was last given (the plant's observation, with the target); the model's
  /// defaults before the first step.
  const PlannerState& state() const { return state_; }
  /// The held object's parameters the plant identified at the last tick (NaN: not identified).
  const ObjectParameters& identified_object() const { return object_; }
  const Task& task() const { return task_; }
  void Event(const std::string& text);

  Plant* plant() { return plant_; }
  const Plant* plant() const { return plant_; }
  /// The simulated world behind the plant, for scripts and figures. Throws InputError naming
  /// `who` when the plant has none (a robot without a simulation cannot be pushed by a script).
  SimulationAccess& simulation(const char* who);
  const std::vector<RunSample>& samples() const { return samples_; }
  const std::vector<AgentUpdate>& updates() const { return updates_; }
  RunLog* log() { return log_.get(); }
  /// Real time: the run's rate and lag (complete after End); lockstep: all zero.
  const RealTimeReport& real_time_report() const { return real_time_; }

 private:
  void Sample(const Policy* policy);
  // moves the agent's new iteration reports into updates_ and the log
  void DrainUpdates();

  const Task& task_;
  Plant* plant_;
  Agent* agent_;
  ClosedLoopSettings settings_;
  std::unique_ptr<RunLog> log_;
  CostEvaluator evaluator_;
  PlannerState state_;
  ObjectParameters object_;
  int target_mocap_ = -1;
  int object_qpos_ = -1;
  double target_[3] = {0, 0, 0};
  double target_vel_[3] = {0, 0, 0};
  double task_target_quat_[4] = {1, 0, 0, 0};
  double target_quat_[4] = {1, 0, 0, 0};
  double target_yaw_ = 0, target_yaw_rate_ = 0;
  std::vector<RunSample> samples_;
  std::vector<AgentUpdate> updates_;
  std::vector<double> term_costs_;
  std::vector<double> plan_qpos_, plan_qvel_;
  uint64_t last_logged_plan_ = 0;
  double next_sample_ = 0;
  double start_time_ = 0;
  double next_frame_ = 0;
  bool started_ = false;  // real time: the planner thread runs
  bool interrupted_ = false;
  std::chrono::steady_clock::time_point wall_start_;
  RealTimeReport real_time_;
  double lag_sum_ms_ = 0;
  int lag_count_ = 0;
  std::vector<AgentUpdate> fresh_;
  const Policy* policy_ = nullptr;
  FrameSink* sink_ = nullptr;
};

}  // namespace dexmpc
