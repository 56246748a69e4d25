/// \file
/// A model's state as one vector, and differences of states in MuJoCo's tangent space.
///
/// A state x is [qpos (nq), qvel (nv), act (na)]; its tangent space has dimension 2nv + na
/// (quaternions of free and ball joints become 3-vectors), the layout of mjd_transitionFD.
#pragma once

#include <mujoco/mujoco.h>

namespace dexmpc {

inline int StateDim(const mjModel* m) { return m->nq + m->nv + m->na; }
inline int TangentDim(const mjModel* m) { return 2 * m->nv + m->na; }

/// Copies d's qpos, qvel, act into x (StateDim values).
void GetState(const mjModel* m, const mjData* d, double* x);

/// Writes x into d's qpos, qvel, act. Does not run any stage of the pipeline.
void SetState(const mjModel* m, mjData* d, const double* x);

/// dx = x2 - x1 in the tangent space (TangentDim values): positions by mj_differentiatePos
/// (per unit time: dt = 1), velocities and activations by subtraction.
void StateDifference(const mjModel* m, const double* x1, const double* x2, double* dx);

/// True when every value of x is finite.
bool IsFinite(const double* x, int n);

}  // namespace dexmpc
