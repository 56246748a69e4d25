// What a planner plans from: the time, the state and the poses of the model's mocap bodies
// (targets and arm bases), as the estimator gives them.
#pragma once

#include <cmath>
#include <vector>

#include <mujoco/mujoco.h>

namespace dexmpc {

struct PlannerState {
  double time = 0;
  std::vector<double> state;       // StateDim(m): qpos, qvel, act
  std::vector<double> mocap_pos;   // 3 * nmocap
  std::vector<double> mocap_quat;  // 4 * nmocap
  // The mass of the model's body "object" as the estimator identified it (kg); NaN: the model's.
  double object_mass = NAN;
  // The change of the object's radius from the model's (m; core/object_radius.h) as the estimator
  // identified it; NaN: the model's radius.
  double object_radius_change = NAN;

  // Sizes the vectors for m, filled from the model's defaults (qpos0, zero velocity, the
  // mocap bodies' poses in the model).
  void Allocate(const mjModel* m);

  // Copies the mocap poses into d.
  void ApplyMocap(mjData* d) const;

  // Copies every field into *out; allocates nothing when out's sizes are this one's already (an
  // out of other sizes is resized).
  void CopyTo(PlannerState* out) const;
};

}  // namespace dexmpc
