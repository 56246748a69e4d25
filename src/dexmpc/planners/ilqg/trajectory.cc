#include "dexmpc/planners/ilqg/trajectory.h"

#include "dexmpc/core/state.h"

namespace dexmpc {

void Trajectory::Allocate(const mjModel* m, const Cost& cost, int horizon_in) {
  horizon = horizon_in;
  ns = StateDim(m);
  nu = m->nu;
  nr = cost.residual_dim();
  nv = m->nv;
  nterms = cost.num_terms();
  states.assign((horizon + 1) * ns, 0.0);
  controls.assign(horizon * nu, 0.0);
  residuals.assign((horizon + 1) * nr, 0.0);
  warmstarts.assign((horizon + 1) * nv, 0.0);
  accelerations.assign((horizon + 1) * nv, 0.0);
  contact_forces.assign(horizon * nv, 0.0);
  term_costs.assign((horizon + 1) * nterms, 0.0);
}

}  // namespace dexmpc
