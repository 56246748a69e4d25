#include "dexmpc/core/planner_state.h"

#include "dexmpc/core/state.h"

namespace dexmpc {

void PlannerState::Allocate(const mjModel* m) {
  state.assign(StateDim(m), 0.0);
  mju_copy(state.data(), m->qpos0, m->nq);
  mocap_pos.assign(3 * m->nmocap, 0.0);
  mocap_quat.assign(4 * m->nmocap, 0.0);
  mocap_vel.assign(3 * m->nmocap, 0.0);
  mocap_angvel.assign(3 * m->nmocap, 0.0);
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
  out->mocap_angvel.assign(mocap_angvel.begin(), mocap_angvel.end());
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
  for (size_t b = 0; 3 * b + 2 < mocap_angvel.size() && 4 * b + 3 < mocap_quat.size(); ++b) {
    const double* w = mocap_angvel.data() + 3 * b;
    if (w[0] == 0 && w[1] == 0 && w[2] == 0) continue;
    // the rotation by w dt (world frame) before the orientation at `time`
    double turn[4];
    const double speed = mju_norm3(w);
    const double axis[3] = {w[0] / speed, w[1] / speed, w[2] / speed};
    mju_axisAngle2Quat(turn, axis, speed * dt);
    mju_mulQuat(d->mocap_quat + 4 * b, turn, mocap_quat.data() + 4 * b);
  }
}

}  // namespace dexmpc
