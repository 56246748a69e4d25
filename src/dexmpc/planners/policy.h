/// \file
/// A plan that a controller can execute: nominal states and controls on knots
/// t_k = start_time + k * timestep, and feedback gains, evaluated at any time by interpolation.
///
/// A published Policy is never changed: the agent publishes a new one instead.
#pragma once

#include <cstdint>
#include <vector>

#include <mujoco/mujoco.h>

namespace dexmpc {

class Policy {
 public:
  /// Sizes every buffer for m and horizon (knots 0..horizon). No allocation after this.
  void Allocate(const mjModel* m, int horizon);

  int horizon() const { return horizon_; }
  double start_time() const { return start_time_; }
  double timestep() const { return timestep_; }
  double end_time() const { return start_time_ + horizon_ * timestep_; }
  bool empty() const { return horizon_ == 0 || !valid_; }

  /// The controls at time t: the nominal controls interpolated linearly between knots, plus,
  /// when state is not null, feedback K (x - x_nominal(t)) (tangent space, zero-order hold of K).
  /// Clamped to the actuators' ranges. Before the start or after the end, the first or last
  /// knot's controls. work: WorkSize() doubles of scratch.
  void Action(const mjModel* m, double t, const double* state, double* ctrl, double* work) const;

  /// The planned qpos and qvel at time t, interpolated linearly (quaternions renormalised).
  void PlannedState(const mjModel* m, double t, double* qpos, double* qvel) const;

  /// The contacts' planned generalized force at time t (nv values, interpolated linearly between
  /// running knots like the controls): J_cᵀ f_c, the force the planned contacts exert on each
  /// dof. A controller that cannot reproduce the plan's contacts by tracking positions (a stiff
  /// world, a compliant arm) feeds its negative forward. Zero when the planner gave none.
  void PlannedContactForce(double t, double* qfrc) const;

  int WorkSize() const { return nx_ + ns_; }

  /// Writes every buffer except the contact forces, which it zeroes; used by planners.
  void Set(double start_time, double timestep, const double* states, const double* controls,
           const double* gains, double cost, uint64_t update);
  /// Writes the contact forces (horizon x nv), after Set.
  void SetContactForces(const double* forces);
  const std::vector<double>& states() const { return states_; }      ///< (horizon+1) x StateDim
  const std::vector<double>& controls() const { return controls_; }  ///< horizon x nu
  const std::vector<double>& gains() const { return gains_; }        ///< horizon x nu x TangentDim
  const std::vector<double>& contact_forces() const { return contact_forces_; }  ///< horizon x nv
  double cost() const { return cost_; }
  uint64_t update() const { return update_; }  ///< the planner's update counter

 private:
  // knot index k and weight w in [0,1) of time t, clamped to the horizon
  void Locate(double t, int last, int* k, double* w) const;
  // Interpolates values given on the running knots 0..horizon-1 (width per knot) at time t into
  // out; returns the knot at or before t.
  int InterpolateRunning(const std::vector<double>& values, int width, double t, double* out) const;
  // Components [first, first + count) of `values` (a row of `width` per knot 0..last) at time t,
  // linearly between the knots around it; returns the knot at or before t.
  int InterpolateKnots(const std::vector<double>& values, int width, int last, double t, int first, int count,
                       double* out) const;

  int horizon_ = 0, ns_ = 0, nx_ = 0, nu_ = 0, nq_ = 0, nv_ = 0;
  bool valid_ = false;
  double start_time_ = 0, timestep_ = 0, cost_ = 0;
  uint64_t update_ = 0;
  std::vector<double> states_, controls_, gains_, contact_forces_;
};

/// Moves the values of `knots` knots (`width` each, knot-major) `shift` knots earlier: knot t takes
/// knot t + shift's, the last knot's repeating at the end; shift <= 0 changes nothing. What a plan
/// shifted to a later start does to values given per knot (its feedback gains).
void ShiftKnotsEarlier(double* values, int knots, int width, int shift);

}  // namespace dexmpc
