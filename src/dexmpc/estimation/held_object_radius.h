/// \file
/// Online identification of the held object's radius from where the fingertips hold it.
///
/// While the fingers hold the object off the floor, each fingertip's sphere touches the object's
/// side: the distance of its centre from the object's axis, less the sphere's radius, is the
/// object's radius (less the contact's depth: a tenth of a millimetre on the world's stiff
/// contacts, measured in docs/estimation.md). The fingertips come from the planning model's
/// kinematics at the encoders' angles, the axis from the object's estimated pose. Each update takes
/// the median over the fingertips whose reading lies within max_change of the model's radius (a
/// fingertip on the lip's rim reads the lip's radius and is outvoted), low-passed at cutoff_hz.
/// Readings are taken once a hold has lasted `settle` seconds and while the object moves slower
/// than max_speed: fingertips still closing on an object being lifted read up to 5 mm off its side.
/// The change is learnt from the first `learn_time` seconds of readings and then kept: an object
/// does not change size, while the estimate's slow errors would accumulate (fingertips on bases
/// estimated again after a move read the object 0.5-1 mm smaller).
///
/// The planner takes the change from the model's radius (ObjectParameters::radius_change) for
/// its object's round geoms (core/object_radius.h), so a larger object than the XML's is grasped
/// where it is: a planner whose object is 3 mm too small sees fingertips that touch the world's
/// object as 3 mm off its own. The change is reported min_held seconds after the first reading
/// and kept when the object is set down or let go (the re-grasp uses it). It moves
/// in steps of at least `resolution`, as coarse as the fingertips and the cameras locate the side
/// to: every change of the planner's model moves its plan (measured in docs/estimation.md).
#pragma once

#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/core/model.h"
#include "dexmpc/core/object_radius.h"
#include "dexmpc/core/platform.h"

namespace dexmpc {

struct HeldObjectRadiusSettings {
  double cutoff_hz = 0.5;     ///< low-pass of the measured radius (Hz)
  double settle = 0.3;        ///< s of holding before the first reading
  double max_speed = 0.05;    ///< m/s: no reading while the object moves faster
  double min_held = 0.5;      ///< s of readings before the change is reported
  double learn_time = 2.0;    ///< s of readings, then the change is kept
  double max_change = 0.008;  ///< m: fingertips reading a larger change are left out
  /// m: the reported change moves only when the filtered one leaves it by more than this (and is
  /// 0 while the filtered one is within this of the model's radius)
  double resolution = 0.0005;
};

class HeldObjectRadius {
 public:
  /// planning: the model whose platform's arms (core/platform.h; each needs its fingertip sphere
  /// geom arm{i}_tip) hold its object. Throws InputError when an element is missing or a setting
  /// is out of range.
  HeldObjectRadius(const mjModel* planning, const Platform& platform, const HeldObjectRadiusSettings& settings);

  /// One update at time t. qpos, qvel: the planning model's positions and velocities, the arms'
  /// measured angles and the object's estimated pose and velocity; held: the fingers hold the
  /// object off the floor. No allocation.
  void Update(double t, const double* qpos, const double* qvel, bool held);

  /// The identified change of the radius from the model's (m), NaN until min_held seconds after
  /// the first reading; it moves in steps of at least settings.resolution.
  double change() const { return reported_; }
  /// The low-passed radius the fingertips read (m; NaN before the first reading).
  double radius() const { return radius_; }
  bool holding() const { return holding_; }

 private:
  const mjModel* m_;
  DataPtr d_;
  ObjectRadius shape_;
  int object_qpos_ = -1, object_dof_ = -1;
  HeldObjectRadiusSettings settings_;
  std::vector<int> tip_geoms_;
  std::vector<double> tip_radius_;
  std::vector<double> readings_;  // per fingertip, this update's
  bool holding_ = false;
  bool reading_ = false;  // the last update read the fingertips
  double held_since_ = 0, first_reading_ = 0, last_time_ = 0;
  double read_ = 0;  // seconds read
  double radius_ = NAN;
  double reported_ = NAN;
};

}  // namespace dexmpc
