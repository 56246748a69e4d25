/// \file
/// Online identification of the held object's mass from the torques the arms apply.
///
/// While the fingers hold the object off the floor, they alone carry it: the sum of the vertical
/// forces the fingertips exert is m (g + a_z). Each arm's fingertip force follows from its joint
/// torques through its fingertip Jacobian: a nearly static arm (counterbalanced, light) balances
/// its motor torques tau, less what holds up its own links (g(q), the model's gravity torques),
/// against the contact: tau - g(q) = J' f, so f = J'^-1 (tau - g(q)), with J the Jacobian of the
/// contact point, taken as the point of the fingertip's sphere that faces the object's axis (a
/// side contact). Where the contact is matters: the friction that carries the object acts at the
/// sphere's surface, so taken at the centre it adds 15% to the mass, and a point 15 degrees up or
/// down the sphere moves the estimate by 15%. Measured on the world (docs/estimation.md) the side
/// point reads 5-10% high; the planning model's own collision at the estimated poses, tried as
/// the contact point, read 40-50% high (the lip's contacts below it take the deepest). The estimate is the
/// low-passed upward force over g; the low-pass averages the object's accelerations out.
///
/// The planner takes the estimate as the mass of its model's object (ObjectParameters::mass),
/// so it plans for the object in the fingers rather than the one in the XML. It is reported once
/// the object has been held for min_held seconds and keeps its last value when the object is set
/// down or let go.
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "dexmpc/core/model.h"
#include "dexmpc/core/arm_joints.h"
#include "dexmpc/core/platform.h"

namespace dexmpc {

struct HeldObjectMassSettings {
  double cutoff_hz = 0.5;  ///< low-pass of the upward force (Hz)
  double min_held = 0.5;   ///< seconds of holding before the estimate is reported
  double min_mass = 0.02;  ///< the estimate is clamped to [min_mass, max_mass] (kg)
  double max_mass = 5.0;
};

class HeldObjectMass {
 public:
  /// planning: the model whose platform's arms (core/platform.h; each needs its fingertip sphere
  /// geom arm{i}_tip) carry its object. Throws InputError when an element is missing or a setting
  /// is out of range.
  HeldObjectMass(const mjModel* planning, const Platform& platform, const HeldObjectMassSettings& settings);

  /// One update at time t. qpos: the planning model's positions, the arms' measured angles and the
  /// object's estimated pose (its axis taken as vertical);
  /// torques: per arm, the joint torques applied (N m, model convention); held: the fingers hold
  /// the object off the floor. No allocation.
  void Update(double t, const double* qpos, std::span<const JointArray> torques, bool held);

  /// The identified mass (kg), NaN until the object has been held min_held seconds.
  double mass() const { return reported_; }
  /// The low-passed upward force of the fingertips while held (N).
  double upward_force() const { return force_; }
  bool holding() const { return holding_; }

 private:
  const mjModel* m_;
  DataPtr d_;  // at zero velocity
  int object_qpos_ = -1;
  HeldObjectMassSettings settings_;
  double gravity_;
  std::vector<std::array<int, kArmJoints>> dofs_;  // per arm
  std::vector<int> tip_geoms_;      // fingertip spheres
  std::vector<double> tip_radius_;  // their radii
  std::vector<double> jacobian_;  // 3 x nv
  std::vector<double> gravity_torques_;  // nv
  bool holding_ = false;
  double held_since_ = 0, last_time_ = 0;
  double force_ = 0;
  double reported_ = NAN;
};

}  // namespace dexmpc
