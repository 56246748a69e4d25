/// \file
/// The agent: runs a planner again and again from the newest state and publishes its plans.
///
/// Two modes:
///  - real time: a planner thread loops (take the newest state, iterate, publish) on the wall
///    clock, as fast as it can or at most once per settings.min_period; Start() and Stop() run it.
///  - lockstep: simulated time drives everything. Tick(t) is called by the loop that owns time;
///    a plan started from the state of time t becomes usable at t + latency, and the next plan
///    starts then (or settings.min_period after t, if that is later), from the state of that
///    time. Runs repeat to the bit on any machine.
#pragma once

#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "dexmpc/agent/policy_exchange.h"
#include "dexmpc/planners/planner.h"

namespace dexmpc {

enum class AgentMode { kLockstep, kRealTime };

struct AgentSettings {
  AgentMode mode = AgentMode::kLockstep;
  double latency = 0.02;        ///< lockstep: seconds from a plan's state to its use (paper: ~20 ms)
  /// Both modes: a plan starts at least this long (s) after the last one started (simulated
  /// time in lockstep, the wall clock in real time); 0: as soon as the last one is published.
  double min_period = 0;
  int report_capacity = 100000;  ///< iteration reports kept for the log (preallocated)
};

/// One planner iteration as the agent saw it: when its state was taken and when the plan
/// became usable, with the planner's own report.
struct AgentUpdate {
  uint64_t update = 0;
  double state_time = 0;
  double publish_time = 0;  ///< lockstep: simulated; real time: the state's time plus wall time spent
  IterationReport report;
};

class Agent {
 public:
  /// The agent borrows the planner for its lifetime; the planner's model sizes the policies.
  /// Throws std::invalid_argument for a latency or min_period that is negative or not finite.
  Agent(Planner* planner, AgentSettings settings);
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  /// The estimator's newest state. Copied under a short lock; no allocation.
  void SetState(const PlannerState& state);
  /// The estimator's newest identification of the held object; the next plan is made with it
  /// (Planner::SetObjectParameters). Copied under the same lock.
  void SetObjectParameters(const ObjectParameters& object);

  /// Lockstep: advances the agent to simulated time t (plans when one is due, publishes when
  /// one is ready). Returns true when a plan was published. Real time: does nothing.
  bool Tick(double t);

  /// Holds planning (true) or lets it go on (false): while held no new plan is started, so no plan
  /// comes from a state the caller no longer trusts (a control process whose state went stale);
  /// the plan in force stays published.
  void Hold(bool held) { held_.store(held); }
  bool held() const { return held_.load(); }

  /// Real time: starts and stops the planner thread.
  void Start();
  void Stop();

  /// The controller's side: the newest usable plan, or nullptr before the first one.
  const Policy* policy() { return exchange_.Acquire(); }

  /// Moves the iteration reports gathered since the last call into out (appended).
  void TakeUpdates(std::vector<AgentUpdate>* out);

  const AgentSettings& settings() const { return settings_; }

 private:
  void PlanOnce(double state_time);
  void Record(const AgentUpdate& update);
  void ThreadLoop();

  Planner* planner_;
  AgentSettings settings_;
  PolicyExchange exchange_;

  std::mutex state_mutex_;
  PlannerState latest_;      // guarded by state_mutex_
  bool has_state_ = false;   // guarded by state_mutex_
  PlannerState working_;     // the planner thread's copy
  ObjectParameters latest_object_;   // guarded by state_mutex_
  ObjectParameters working_object_;  // the planner thread's copy

  std::mutex report_mutex_;
  std::vector<AgentUpdate> updates_;  // guarded by report_mutex_; capacity reserved
  uint64_t update_count_ = 0;

  // lockstep
  bool busy_ = false;
  double ready_time_ = 0;
  double next_start_ = -INFINITY;  // lockstep: the earliest start of the next plan
  AgentUpdate pending_;

  // real time
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> held_{false};
};

}  // namespace dexmpc
