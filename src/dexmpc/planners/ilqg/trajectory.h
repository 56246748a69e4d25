/// \file
/// A rolled-out trajectory: states, controls, residuals and costs on knots 0..horizon.
#pragma once

#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/task/cost.h"

namespace dexmpc {

struct Trajectory {
  int horizon = 0;
  int ns = 0, nu = 0, nr = 0, nv = 0, nterms = 0;
  double start_time = 0;
  double timestep = 0;
  std::vector<double> states;      ///< (horizon+1) x ns
  std::vector<double> controls;    ///< horizon x nu (knot horizon has none)
  std::vector<double> residuals;   ///< (horizon+1) x nr, sensors at each knot's state
  std::vector<double> warmstarts;  ///< (horizon+1) x nv: the solver warm start at each knot
  std::vector<double> accelerations;  ///< (horizon+1) x nv: qacc at each knot, as the solver found it
  std::vector<double> contact_forces;  ///< horizon x nv: contacts' generalized force at each knot
  std::vector<double> term_costs;  ///< (horizon+1) x nterms
  double total_cost = 0;
  bool diverged = false;           ///< a state became non-finite

  void Allocate(const mjModel* m, const Cost& cost, int horizon);
  double* state(int t) { return states.data() + t * ns; }
  const double* state(int t) const { return states.data() + t * ns; }
  double* control(int t) { return controls.data() + t * nu; }
  const double* control(int t) const { return controls.data() + t * nu; }
  double* residual(int t) { return residuals.data() + t * nr; }
  const double* residual(int t) const { return residuals.data() + t * nr; }
  double* warmstart(int t) { return warmstarts.data() + t * nv; }
  const double* warmstart(int t) const { return warmstarts.data() + t * nv; }
  double* acceleration(int t) { return accelerations.data() + t * nv; }
  const double* acceleration(int t) const { return accelerations.data() + t * nv; }
  double* contact_force(int t) { return contact_forces.data() + t * nv; }
  const double* contact_force(int t) const { return contact_forces.data() + t * nv; }
};

}  // namespace dexmpc
