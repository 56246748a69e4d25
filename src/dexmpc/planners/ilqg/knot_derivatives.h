// Derivatives of the dynamics and the cost at one knot of a trajectory.
#pragma once

#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/planners/ilqg/backward_pass.h"
#include "dexmpc/task/cost.h"

namespace dexmpc {

// Per-thread scratch for ComputeKnotDerivatives.
struct KnotWorkspace {
  void Allocate(const mjModel* m);
  std::vector<double> A, B, C, D;  // row-major outputs of mjd_transitionFD
  CostWorkspace cost;
};

// Fills `out` at a knot: A, B by mjd_transitionFD (forward or centred differences) and the
// cost's gradient and Gauss-Newton Hessian from the sensor Jacobians of the same call. With
// is_final, only the cost's state derivatives (control terms left out). d's state, controls,
// warm start and time are set from the arguments; d->time is restored after
// mjd_transitionFD, which in MuJoCo 2.2.2 advances it.
void ComputeKnotDerivatives(const mjModel* m, mjData* d, const Cost& cost, double time,
                            const double* state, const double* ctrl, const double* warmstart,
                            const double* residuals, bool is_final, double epsilon, bool centered,
                            KnotWorkspace* work, KnotDerivatives* out);

}  // namespace dexmpc
