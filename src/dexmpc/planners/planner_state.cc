#include "dexmpc/planners/planner_state.h"

#include "dexmpc/core/state.h"

namespace dexmpc {

void PlannerState::Allocate(const mjModel* m) {
  state.assign(StateDim(m), 0.0);
  mju_copy(state.data(), m->qpos0, m->nq);
  mocap_pos.assign(3 * m->nmocap, 0.0);
  mocap_quat.assign(4 * m->nmocap, 0.0);
  for (int b = 0; b < m->nbody; ++b) {
    const int id = m->body_mocapid[b];
    if (id < 0) continue;
    mju_copy3(mocap_pos.data() + 3 * id, m->body_pos + 3 * b);
    mju_copy4(mocap_quat.data() + 4 * id, m->body_quat + 4 * b);
  }
}

void PlannerState::ApplyMocap(mjData* d) const {
  mju_copy(d->mocap_pos, mocap_pos.data(), static_cast<int>(mocap_pos.size()));
  mju_copy(d->mocap_quat, mocap_quat.data(), static_cast<int>(mocap_quat.size()));
}

}  // namespace dexmpc
