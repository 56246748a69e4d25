/// \file
/// What a planner plans from: the time, the state and the poses of the model's mocap bodies
/// (targets and arm bases), as the estimator gives them, with the velocities the task's script
/// gives its moving targets.
#pragma once

#include <cmath>
#include <vector>

#include <mujoco/mujoco.h>

namespace dexmpc {

struct PlannerState {
  double time = 0;
  std::vector<double> state;       ///< StateDim(m): qpos, qvel, act
  std::vector<double> mocap_pos;   ///< 3 * nmocap
  std::vector<double> mocap_quat;  ///< 4 * nmocap
  /// 3 * nmocap: each mocap body's linear velocity (m/s) over the planning horizon; a planner
  /// moves the body along it from mocap_pos at `time` (zero: the body stands still). A scripted
  /// target's is known ahead (ClosedLoop::SetTarget); the estimator leaves the bases' at zero.
  std::vector<double> mocap_vel;
  /// 3 * nmocap: each mocap body's angular velocity (rad/s, world frame) over the horizon; a
  /// planner turns the body at it from mocap_quat at `time` (zero: the orientation stays). A
  /// scripted turn of the target gives its rate (ClosedLoop::SetTargetYaw).
  std::vector<double> mocap_angvel;

  /// Sizes the vectors for m, filled from the model's defaults (qpos0, zero velocity, the
  /// mocap bodies' poses in the model).
  void Allocate(const mjModel* m);

  /// Copies the mocap poses at the state's time into d: ApplyMocapAt(d, time).
  void ApplyMocap(mjData* d) const;

  /// Copies the mocap poses at time t into d: the positions moved along mocap_vel and the
  /// orientations turned at mocap_angvel for t - time.
  void ApplyMocapAt(mjData* d, double t) const;

  /// Moves d's mocap positions to time t, and turns the orientations of the bodies that turn
  /// (nonzero mocap_angvel); leaves the others' orientations: a step normalizes d's mocap
  /// quaternions in place, and copying the estimator's (unit within an ulp) again at every step
  /// would move a rollout's bits.
  void MoveMocapTo(mjData* d, double t) const;

  /// Copies every field into *out; allocates nothing when out's sizes are this one's already (an
  /// out of other sizes is resized).
  void CopyTo(PlannerState* out) const;
};

/// The held object as the estimator identified it, for the planner's model
/// (Planner::SetObjectParameters): a parameter of the model, not of the state.
struct ObjectParameters {
  double mass = NAN;           ///< kg; NaN: not identified (the model's)
  double radius_change = NAN;  ///< from the model's radius (m; core/object_radius.h); NaN: the model's
};

}  // namespace dexmpc
