#include "dexmpc/core/state.h"

#include <cmath>

namespace dexmpc {

void GetState(const mjModel* m, const mjData* d, double* x) {
  mju_copy(x, d->qpos, m->nq);
  mju_copy(x + m->nq, d->qvel, m->nv);
  mju_copy(x + m->nq + m->nv, d->act, m->na);
}

void SetState(const mjModel* m, mjData* d, const double* x) {
  mju_copy(d->qpos, x, m->nq);
  mju_copy(d->qvel, x + m->nq, m->nv);
  mju_copy(d->act, x + m->nq + m->nv, m->na);
}

void StateDifference(const mjModel* m, const double* x1, const double* x2, double* dx) {
  mj_differentiatePos(m, dx, 1.0, x1, x2);
  const int rest = m->nv + m->na;
  const double* v1 = x1 + m->nq;
  const double* v2 = x2 + m->nq;
  for (int i = 0; i < rest; ++i) dx[m->nv + i] = v2[i] - v1[i];
}

bool IsFinite(const double* x, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

}  // namespace dexmpc
