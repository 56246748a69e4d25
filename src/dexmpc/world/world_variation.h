/// \file
/// How a simulated world differs from the model it was loaded from: the held object's mass and
/// radius and the fingertips' friction (WorldVariation: margin sweeps, docs/sweep.md, draw these to
/// meet the controller with an object that is not the planning model's), and each arm's dynamics
/// drawn around the real Phantom's (ArmDynamics: the hidden errors of world/simulated_phantom.h).
///
/// Applied to the world's own mjModel copy after loading; the planning model never changes.
#pragma once

#include "dexmpc/core/arm_joints.h"
#include "dexmpc/core/platform.h"

#include <array>
#include <cmath>
#include <string>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

namespace dexmpc {

struct WorldVariation {
  /// The object's mass (kg); NaN keeps the model's. The inertia is scaled as a solid cylinder's.
  double object_mass = NAN;
  /// Added to the radius of every geom of the object (body, side and lip alike), m; the inertia
  /// follows as a solid cylinder's of the new radius.
  double object_radius_delta = 0;
  /// The sliding friction of every contact pair of a fingertip geom (arm{i}_tip) and a geom of
  /// the object; NaN keeps it.
  double fingertip_friction = NAN;

  bool empty() const {
    return std::isnan(object_mass) && object_radius_delta == 0 && std::isnan(fingertip_friction);
  }
};

/// Applies `variation` to the world model `m` (its platform: `platform`, whose file errors name)
/// and recomputes its constants (mj_setConst). Throws InputError naming the file and element when
/// the model has no object or no cylinder geom on it (for a mass or radius change), no fingertip-object contact
/// pair (for a friction change), or when a value is out of range (mass <= 0, a radius that would be
/// <= 1 mm, friction < 0).
void ApplyWorldVariation(mjModel* m, const Platform& platform, const WorldVariation& variation);

/// One world arm's dynamics as its model carries them (docs/robot.md, "The world's arm dynamics"):
/// its three bodies' inertials, its joints' reflected rotor inertia and friction, and the first
/// moment of its parallelogram's crank, which a serial chain cannot carry as a body (it turns with
/// the shin's angle about the shoulder, not about the elbow) and the world applies as a gravity
/// torque of its own (CrankGravity).
struct ArmDynamics {
  std::array<double, kArmJoints> mass{};          ///< kg: turntable, thigh, shin
  std::array<Eigen::Vector3d, kArmJoints> com{};  ///< centre of mass, body frame (m)
  /// principal inertia at the centre of mass (kg m^2), along the model's own principal axes
  std::array<Eigen::Vector3d, kArmJoints> inertia{};
  JointArray armature{};      ///< kg m^2 at the model joints (reflected rotor inertia)
  JointArray damping{};       ///< viscous friction at the model joints (N m s/rad)
  JointArray frictionloss{};  ///< Coulomb friction at the model joints (N m)
  double crank_moment = 0;    ///< kg m along the shin's x axis; 0 for an arm without a crank

  bool operator==(const ArmDynamics&) const = default;
};

/// Relative deviations of a real arm from its nominal dynamics: each value is nominal x (1 + e).
struct ArmDynamicsErrors {
  std::array<double, kArmJoints> mass{};     ///< the body's mass (its inertia follows it)
  std::array<double, kArmJoints> com{};      ///< the centre of mass's distance from the body's origin
  std::array<double, kArmJoints> inertia{};  ///< the rotational inertia beyond the mass's
  JointArray armature{}, damping{}, frictionloss{};
  double crank_moment = 0;
  JointArray torque_limit{};  ///< the motors' (applied by the driver, world/simulated_phantom.h)

  bool operator==(const ArmDynamicsErrors&) const = default;
};

/// Bounds of drawn deviations (uniform in [-bound, bound]); docs/robot.md says why these.
struct ArmDynamicsErrorBounds {
  double mass = 0.10, com = 0.10, inertia = 0.10, armature = 0.10, crank_moment = 0.10;
  double damping = 0.30, frictionloss = 0.30;  ///< friction varies most from device to device
  double torque_limit = 0.05;
};

/// The arm's dynamics in m.
ArmDynamics ReadArmDynamics(const mjModel* m, const ModelArm& arm);
/// Writes `dynamics` into m (bodies' mass, ipos and inertia, the joints' armature, damping and
/// frictionloss, the crank's numeric) and recomputes m's constants (mj_setConst). Throws
/// InputError naming the file and arm for a non-positive mass or inertia, negative friction or
/// armature, or a crank moment on an arm whose model has no crank numeric.
void WriteArmDynamics(mjModel* m, const ModelArm& arm, const ArmDynamics& dynamics, const std::string& path);
/// nominal with every value scaled by (1 + its error).
ArmDynamics VaryArmDynamics(const ArmDynamics& nominal, const ArmDynamicsErrors& errors);

/// The generalized forces (model joints yaw, thigh, shin; N m) with which gravity pulls on the
/// arm's crank at d's kinematics (mj_kinematics done): the crank's first moment along the shin's
/// x axis, turning with the shin's orientation about the shoulder. Zero for an arm without one.
JointArray CrankGravity(const mjModel* m, const mjData* d, const ModelArm& arm);

}  // namespace dexmpc
