/// \file
/// The interface every planner implements, so the agent can run any of them.
#pragma once

#include "dexmpc/core/planner_state.h"
#include "dexmpc/planners/policy.h"

namespace dexmpc {

/// Wall-clock time of one iteration's phases, in milliseconds (the paper's Fig. 4).
struct PlannerTimes {
  double rollout = 0;      ///< the warm-start rollout from the new state
  double derivatives = 0;  ///< dynamics and cost derivatives, after the rollout ended (with two or
                           ///< more threads they begin during it, on the knots it has passed)
  double backward = 0;     ///< the backward pass (with its retries)
  double forward = 0;      ///< the line search's rollouts
  double total = 0;
};

struct IterationReport {
  PlannerTimes times;
  double warm_start_cost = 0;  ///< cost of the warm start rolled out from the new state
  double cost = 0;             ///< cost of the plan the iteration ends with
  double alpha = 0;            ///< accepted step size, 0 when no step was accepted
  int line_search_rollouts = 0;  ///< candidates the line search rolled out
  double regularization = 0;   ///< mu after the iteration
  bool improved = false;
  /// knots by which the last plan's gains were shifted to follow a warm start that stayed the plan
  /// (no step accepted); 0 otherwise
  int gains_shift = 0;
};

class Planner {
 public:
  virtual ~Planner() = default;
  /// The state to plan from; the next Iterate() starts from it.
  virtual void SetState(const PlannerState& state) = 0;
  /// The held object's identified parameters to plan with from the next Iterate() on; a NaN keeps
  /// the value in force. A planner whose model has no object ignores them (the default).
  virtual void SetObjectParameters(const ObjectParameters& object) { (void)object; }
  /// One iteration of the optimiser from the last state, warm-started from the last plan.
  virtual IterationReport Iterate() = 0;
  /// Writes the current plan into policy (allocated by AllocatePolicy). No allocation.
  virtual void GetPolicy(Policy* policy) const = 0;
  virtual void AllocatePolicy(Policy* policy) const = 0;
  /// Forgets the warm start.
  virtual void Reset() = 0;
  /// How many iterations the agent runs per update (each from the same state).
  virtual int iterations_per_update() const { return 1; }
};

}  // namespace dexmpc
