/// \file
/// Rolling a control law out on the planning model.
#pragma once

#include <algorithm>
#include <cmath>

#include <mujoco/mujoco.h>

#include "dexmpc/core/contact_force.h"
#include "dexmpc/core/planner_state.h"
#include "dexmpc/core/state.h"
#include "dexmpc/planners/ilqg/trajectory.h"
#include "dexmpc/task/cost.h"

namespace dexmpc {

/// Clamps ctrl to the actuators' control ranges.
void ClampControls(const mjModel* m, double* ctrl);

/// What seeds the constraint solver in a rollout, so that the result depends only on the inputs.
struct RolloutWarmStart {
  /// nv values for the first step; each later step starts from the one before's accelerations,
  /// as mj_step does. Used when per_knot is null.
  const double* first = nullptr;
  /// (horizon+1) x nv values, one per knot: a nearby trajectory's accelerations (the nominal's,
  /// for a line-search candidate). In contact, the previous step's accelerations are a poor
  /// start (3-7 solver iterations a step on a grasp); a nearby trajectory's are a good one.
  const double* per_knot = nullptr;
};

/// Rolls out from `x0` at `t0`, the mocap bodies at each knot where `scene` puts them at the knot's
/// time (a moving target moves along the horizon): at each knot t < horizon, the law
/// `control(t, state, ctrl)` writes the controls (clamped afterwards), one mj_step follows.
/// The final knot's residuals come from mj_forward with zero controls. Each knot's accelerations
/// (qacc, as the constraint solver found them) are recorded: they warm-start its derivatives.
/// Each running knot's contact forces (J_cᵀ f_c, nv values) are recorded for controllers that
/// feed them forward. Sets total_cost (running costs plus the final cost without control terms)
/// and marks a non-finite state as diverged (its cost is then +infinity).
template <typename ControlLaw>
void Rollout(const mjModel* m, mjData* d, const Cost& cost, const PlannerState& scene, double t0, const double* x0,
             const RolloutWarmStart& warmstart, ControlLaw&& control, Trajectory* out) {
  out->start_time = t0;
  out->timestep = m->opt.timestep;
  out->diverged = false;
  SetState(m, d, x0);
  if (!warmstart.per_knot) mju_copy(d->qacc_warmstart, warmstart.first, m->nv);
  d->time = t0;
  scene.ApplyMocapAt(d, t0);
  double total = 0;
  for (int t = 0; t <= out->horizon; ++t) {
    const bool running = t < out->horizon;  // (not a null control: with nu = 0 every one is)
    if (t > 0) scene.MoveMocapTo(d, t0 + t * out->timestep);
    if (warmstart.per_knot) mju_copy(d->qacc_warmstart, warmstart.per_knot + t * m->nv, m->nv);
    if (running) {
      double* u = out->control(t);
      GetState(m, d, out->state(t));
      control(t, out->state(t), u);
      ClampControls(m, u);
      mju_copy(d->ctrl, u, m->nu);
      mju_copy(out->warmstart(t), d->qacc_warmstart, m->nv);
      mj_step(m, d);  // sensors, qacc and constraint forces in d now belong to the state before the step
      mju_copy(out->acceleration(t), d->qacc, m->nv);
      ContactGeneralizedForce(m, d, out->contact_force(t));
    } else {
      mju_zero(d->ctrl, m->nu);
      mju_copy(out->warmstart(t), d->qacc_warmstart, m->nv);
      GetState(m, d, out->state(t));
      mj_forward(m, d);
      mju_copy(out->acceleration(t), d->qacc, m->nv);
    }
    cost.Residuals(d->sensordata, d->ctrl, out->residual(t));
    double* terms = out->term_costs.data() + t * out->nterms;
    total += running ? cost.Value(out->residual(t), terms) : cost.FinalValue(out->residual(t), terms);
    if (!IsFinite(out->state(t), out->ns) || !std::isfinite(total)) {
      out->diverged = true;
      out->total_cost = INFINITY;
      // keep the trajectory well-defined for later readers
      for (int k = t; k <= out->horizon; ++k) mju_copy(out->state(k), x0, out->ns);
      return;
    }
  }
  out->total_cost = total;
}

}  // namespace dexmpc
