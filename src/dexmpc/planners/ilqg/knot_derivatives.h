/// \file
/// Derivatives of the dynamics and the cost at one knot of a trajectory.
#pragma once

#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/planners/ilqg/backward_pass.h"
#include "dexmpc/task/cost.h"

namespace dexmpc {

/// Per-thread scratch for ComputeKnotDerivatives.
struct KnotWorkspace {
  void Allocate(const mjModel* m);
  std::vector<double> A, B, C, D;  ///< row-major outputs of mjd_transitionFD
  CostWorkspace cost;
  /// Every sensor of the model is one of MuJoCo's own position-stage sensors (set by Allocate):
  /// the final knot's sensor derivatives then take position nudges of the kinematics only.
  bool position_sensors_only = false;
  std::vector<double> qpos, dq, sensors, sensors_plus;  ///< scratch of that path
};

/// Fills `out` at a knot: A, B by mjd_transitionFD (forward or centred differences) and the
/// cost's gradient and Gauss-Newton Hessian from the sensor Jacobians of the same call. With
/// is_final, only the cost's state derivatives (control terms left out); when
/// work->position_sensors_only, their sensor Jacobian comes from nudging the positions through
/// the kinematics and the position-stage sensors alone (velocity columns are zero), about a
/// tenth of an mjd_transitionFD, the same Jacobian to rounding. d's state, controls,
/// warm start and time are set from the arguments; d->time is restored after
/// mjd_transitionFD, which in MuJoCo 2.2.2 advances it.
///
/// `warmstart` seeds the constraint solver of every nudge. Pass the knot's own accelerations
/// (Trajectory::acceleration): each nudge then converges in about one solver iteration. From the
/// previous step's accelerations (the warm start a rollout steps with) a grasp takes 3-7
/// iterations per nudge and the call costs 1.5-3x as much; the derivatives agree to the
/// solver's tolerance either way.
void ComputeKnotDerivatives(const mjModel* m, mjData* d, const Cost& cost, double time,
                            const double* state, const double* ctrl, const double* warmstart,
                            const double* residuals, bool is_final, double epsilon, bool centered,
                            KnotWorkspace* work, KnotDerivatives* out);

}  // namespace dexmpc
