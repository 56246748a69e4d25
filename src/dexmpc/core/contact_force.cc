#include "dexmpc/core/contact_force.h"

namespace dexmpc {

void ContactGeneralizedForce(const mjModel* m, mjData* d, mjtNum* qfrc) {
  if (d->nefc == 0) {
    mju_zero(qfrc, m->nv);
    return;
  }
  mjMARKSTACK;
  mjtNum* force = mj_stackAlloc(d, d->nefc);
  for (int i = 0; i < d->nefc; ++i) {
    const int type = d->efc_type[i];
    const bool contact = type == mjCNSTR_CONTACT_FRICTIONLESS || type == mjCNSTR_CONTACT_PYRAMIDAL ||
                         type == mjCNSTR_CONTACT_ELLIPTIC;
    force[i] = contact ? d->efc_force[i] : 0;
  }
  mj_mulJacTVec(m, d, qfrc, force);
  mjFREESTACK;
}

}  // namespace dexmpc
