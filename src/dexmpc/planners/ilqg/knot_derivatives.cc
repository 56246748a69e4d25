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
  position_sensors_only = true;
  for (int i = 0; i < m->nsensor; ++i) {
    position_sensors_only &= m->sensor_needstage[i] == mjSTAGE_POS && m->sensor_type[i] != mjSENS_USER;
  }
  qpos.assign(m->nq, 0.0);
  dq.assign(m->nv, 0.0);
  sensors.assign(m->nsensordata, 0.0);
  sensors_plus.assign(m->nsensordata, 0.0);
}

namespace {

// The position-stage computations that MuJoCo's position sensors read, then the sensors.
void PositionSensors(const mjModel* m, mjData* d) {
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_camlight(m, d);
  mj_tendon(m, d);
  mj_transmission(m, d);
  mj_sensorPos(m, d);
}

// C (nsensordata x nx, row-major) of position-stage sensors at d's qpos: the position columns
// by nudging qpos along each tangent direction (mj_integratePos), as mjd_transitionFD does; the
// velocity and activation columns are zero.
void PositionSensorJacobian(const mjModel* m, mjData* d, double epsilon, bool centered, KnotWorkspace* work) {
  const int nx = TangentDim(m);
  const int ns = m->nsensordata;
  std::fill(work->C.begin(), work->C.end(), 0.0);
  mju_copy(work->qpos.data(), d->qpos, m->nq);
  if (!centered) {
    PositionSensors(m, d);
    mju_copy(work->sensors.data(), d->sensordata, ns);
  }
  for (int i = 0; i < m->nv; ++i) {
    mju_zero(work->dq.data(), m->nv);
    work->dq[i] = epsilon;
    mju_copy(d->qpos, work->qpos.data(), m->nq);
    mj_integratePos(m, d->qpos, work->dq.data(), 1);
    PositionSensors(m, d);
    mju_copy(work->sensors_plus.data(), d->sensordata, ns);
    if (centered) {
      work->dq[i] = -epsilon;
      mju_copy(d->qpos, work->qpos.data(), m->nq);
      mj_integratePos(m, d->qpos, work->dq.data(), 1);
      PositionSensors(m, d);
    }
    const double* minus = centered ? d->sensordata : work->sensors.data();
    const double scale = 1.0 / (centered ? 2 * epsilon : epsilon);
    for (int r = 0; r < ns; ++r) work->C[r * nx + i] = (work->sensors_plus[r] - minus[r]) * scale;
  }
  mju_copy(d->qpos, work->qpos.data(), m->nq);
}

}  // namespace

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
  if (is_final && work->position_sensors_only) {
    PositionSensorJacobian(m, d, epsilon, centered, work);
  } else {
    mjd_transitionFD(m, d, epsilon, centered ? 1 : 0, is_final ? nullptr : work->A.data(),
                     is_final ? nullptr : work->B.data(), work->C.data(), work->D.data());
  }
  d->time = time;
  if (!is_final) {
    out->A = Eigen::Map<const RowMatrix>(work->A.data(), nx, nx);
    out->B = Eigen::Map<const RowMatrix>(work->B.data(), nx, nu);
  }
  cost.Derivatives(residuals, work->C.data(), work->D.data(), nx, !is_final, &work->cost, out->cx,
                   out->cu, out->cxx, out->cuu, out->cux);
}

}  // namespace dexmpc
