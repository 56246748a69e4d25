#include "dexmpc/planners/ilqg/knot_derivatives.h"

#include "dexmpc/core/state.h"

namespace dexmpc {

void KnotWorkspace::Allocate(const mjModel* m) {
  const int nx = TangentDim(m);
  A.assign(nx * nx, 0.0);
  B.assign(nx * m->nu, 0.0);
  C.assign(m->nsensordata * nx, 0.0);
  D.assign(m->nsensordata * m->nu, 0.0);
  cost.Allocate(nx, m->nu);
}

void ComputeKnotDerivatives(const mjModel* m, mjData* d, const Cost& cost, double time,
                            const double* state, const double* ctrl, const double* warmstart,
                            const double* residuals, bool is_final, double epsilon, bool centered,
                            KnotWorkspace* work, KnotDerivatives* out) {
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int nx = TangentDim(m);
  const int nu = m->nu;
  SetState(m, d, state);
  if (ctrl) {
    mju_copy(d->ctrl, ctrl, nu);
  } else {
    mju_zero(d->ctrl, nu);
  }
  mju_copy(d->qacc_warmstart, warmstart, m->nv);
  d->time = time;
  mjd_transitionFD(m, d, epsilon, centered ? 1 : 0, is_final ? nullptr : work->A.data(),
                   is_final ? nullptr : work->B.data(), work->C.data(), work->D.data());
  d->time = time;
  if (!is_final) {
    out->A = Eigen::Map<const RowMatrix>(work->A.data(), nx, nx);
    out->B = Eigen::Map<const RowMatrix>(work->B.data(), nx, nu);
  }
  cost.Derivatives(residuals, work->C.data(), work->D.data(), nx, !is_final, &work->cost, out->cx,
                   out->cu, out->cxx, out->cuu, out->cux);
}

}  // namespace dexmpc
