/// \file
/// The generalized force that contacts alone exert, J_contactᵀ f_contact, from the constraint
/// forces of the last mj_forward (or of the forward part of the last mj_step).
#pragma once

#include <mujoco/mujoco.h>

namespace dexmpc {

/// Writes nv values to qfrc: qfrc_constraint without the rows of joint limits, equalities and
/// friction loss. Uses d's stack for scratch; allocates nothing.
void ContactGeneralizedForce(const mjModel* m, mjData* d, mjtNum* qfrc);

}  // namespace dexmpc
