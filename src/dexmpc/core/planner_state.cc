#include "dexmpc/core/planner_state.h"

#include "dexmpc/core/state.h"

namespace dexmpc {

void PlannerState::Allocate(const mjModel* m) {
  state.assign(StateDim(m), 0.0);
  mju_copy(state.data(), m->qpos0, m->nq);
  mocap_pos.assign(3 * m->nmocap, 0.0);
  mocap_quat.assign(4 * m->nmocap, 0.0);
  mocap_vel.assign(3 * m->nmocap, 0.0);
  for (int b = 0; b < m->nbody; ++b) {
    const int id = m->body_mocapid[b];
    if (id < 0) continue;
    mju_copy3(mocap_pos.data() + 3 * id, m->body_pos + 3 * b);
    mju_copy4(mocap_quat.data() + 4 * id, m->body_quat + 4 * b);
  }
}

void PlannerState::CopyTo(PlannerState* out) const {
  out->time = time;
  out->state.assign(state.begin(), state.end());
  out->mocap_pos.assign(mocap_pos.begin(), mocap_pos.end());
  out->mocap_quat.assign(mocap_quat.begin(), mocap_quat.end());
  out->mocap_vel.assign(mocap_vel.begin(), mocap_vel.end());
}

void PlannerState::ApplyMocap(mjData* d) const { ApplyMocapAt(d, time); }

void PlannerState::ApplyMocapAt(mjData* d, double t) const {
  mju_copy(d->mocap_quat, mocap_quat.data(), static_cast<int>(mocap_quat.size()));
  MoveMocapTo(d, t);
}

void PlannerState::MoveMocapTo(mjData* d, double t) const {
  const double dt = t - time;
  for (size_t i = 0; i < mocap_pos.size(); ++i) {
    d->mocap_pos[i] = mocap_pos[i] + (i < mocap_vel.size() ? dt * mocap_vel[i] : 0.0);
  }
}

}  // namespace dexmpc
