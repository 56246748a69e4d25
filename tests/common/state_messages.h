// An estimated-state message for model m: valid (flag bit 0), the model's sizes, every qpos
// `q`, the velocities zero and every mocap body at the origin, unrotated.
#pragma once

#include <mujoco/mujoco.h>

#include "dexmpc/net/messages.h"

namespace dexmpc::testing {

inline net::EstimatedState StateMessage(const mjModel* m, double time, double q = 0) {
  net::EstimatedState s;
  s.time = time;
  s.flags = 1;
  s.nq = m->nq;
  s.nv = m->nv;
  s.nmocap = m->nmocap;
  for (int b = 0; b < m->nmocap; ++b) s.mocap[b] = {0, 0, 0, 1, 0, 0, 0};
  for (int i = 0; i < m->nq; ++i) s.qpos[i] = q;
  return s;
}

}  // namespace dexmpc::testing
