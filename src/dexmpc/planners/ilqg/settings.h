/// \file
/// iLQG's settings, with defaults; a task overrides them with `<numeric name="planner:KEY">`.
#pragma once

#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace dexmpc {

struct IlqgSettings {
  int horizon = 30;                  ///< knots N of the plan (planner:horizon)
  double timestep = 0;               ///< planning step in s; 0: the model's (planner:timestep)
  int iterations = 1;                ///< iLQG iterations per re-plan (planner:iterations)
  double regularization_init = 1;    ///< Levenberg-Marquardt mu on Vxx at start (planner:regularization_init)
  double regularization_min = 1e-6;  ///< below this mu is set to 0 (planner:regularization_min)
  double regularization_max = 1e10;  ///< above this the iteration gives up (planner:regularization_max)
  double regularization_factor = 1.6;  ///< growth factor of the schedule (planner:regularization_factor)
  int line_search_steps = 6;         ///< step sizes alpha = 10^linspace(0, min_exponent, steps) (planner:line_search_steps)
  double line_search_min_exponent = -3;  ///< smallest alpha is 10^this (planner:line_search_min_exponent)
  /// step sizes rolled out together, largest first; the search stops at the first batch with an
  /// accepted step and takes its lowest cost; 0: all at once (planner:line_search_batch)
  int line_search_batch = 2;
  double accept_ratio = 0;           ///< accept a step when actual/expected reduction > this (planner:accept_ratio)
  double fd_epsilon = 1e-6;          ///< finite-difference step of mjd_transitionFD (planner:fd_epsilon)
  int fd_centered = 0;               ///< 1: centred differences (planner:fd_centered)
  double mpr_tolerance = 0;          ///< >0: override the model's opt.mpr_tolerance while planning (planner:mpr_tolerance)
  double feedback_scale = 1;         ///< scale of K in the forward pass (planner:feedback_scale)
  /// differentiate every k-th knot and the last running one, interpolate between
  /// (planner:derivative_skip; DifferentiatedKnots says which)
  int derivative_skip = 1;
  /// the planner's models collide fingertips (spheres) with cylinders in closed form, whatever the
  /// world does (core/sphere_cylinder_collision.h; planner:analytic_sphere_cylinder, 0 or 1)
  bool analytic_sphere_cylinder = false;
};

/// The running knots of a horizon whose derivatives are evaluated with `skip` (>= 1): 0, skip,
/// 2 skip, ... and the last one, horizon - 1. A multiple of skip closer than skip / 2 to the last
/// is left to the interpolation (horizon 30, skip 4: 0, 4, ..., 24, 29, not 28 and 29), so from
/// skip 3 on no evaluation is spent on the knot next to the last. Skip 1 gives every knot.
std::vector<int> DifferentiatedKnots(int horizon, int skip);

/// Reads the planner:* numeric fields of a task's model over the defaults. Throws InputError
/// naming the file and field on an unknown key or a value out of range.
IlqgSettings ReadIlqgSettings(const mjModel* m, const std::string& file);

}  // namespace dexmpc
