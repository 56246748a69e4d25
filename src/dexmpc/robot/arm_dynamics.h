/// \file
/// An arm's joint torques, linear in its dynamic parameters: tau = Y(q, q_dot, q_ddot) pi.
///
/// The arm is the platform's serial chain (core/platform.h): turntable (yaw), thigh and shin, each
/// a rigid body, plus per joint a reflected rotor inertia, viscous and Coulomb friction, plus the
/// first moment of the parallelogram's crank that turns with the shin's orientation about the
/// shoulder (world/world_variation.h, ArmDynamics). The torques are those the motors must give at
/// the model joints (yaw, thigh, shin; N m) for the motion against gravity, as MuJoCo's inverse
/// dynamics counts them (mj_inverse, with the crank's gravity as an applied force): Newton-Euler
/// on the model's own body frames and joint axes (its kinematics: mj_kinematics), so that a
/// calibrated planning model's kinematics serve.
///
/// The parameters, kArmDynamicsParameters of them, in this order:
///   per body (turntable, thigh, shin), 10: mass m (kg); first moment m c (kg m, body frame:
///     x, y, z); inertia about the body's origin in its frame (kg m^2: xx, yy, zz, xy, xz, yz)
///   per model joint (yaw, thigh, shin): rotor inertia (kg m^2: the joint's armature), viscous
///     friction (N m s/rad), Coulomb friction (N m, times the sign of the joint's velocity)
///   the crank's first moment along the shin's x axis (kg m)
/// Many are not identifiable from joint torques (a mass at a joint's axis makes no torque about
/// it, parallel axes fold bodies into each other): calibration/dynamics_fit.h finds which are.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "dexmpc/core/arm_joints.h"
#include "dexmpc/core/platform.h"

namespace dexmpc {

inline constexpr int kBodyParameters = 10;
inline constexpr int kArmDynamicsParameters = 3 * kBodyParameters + 3 * kArmJoints + 1;
/// the first index of each kind
inline constexpr int kArmatureParameter = 3 * kBodyParameters;
inline constexpr int kViscousParameter = kArmatureParameter + kArmJoints;
inline constexpr int kCoulombParameter = kViscousParameter + kArmJoints;
inline constexpr int kCrankParameter = kCoulombParameter + kArmJoints;

using ArmDynamicsParameters = Eigen::Matrix<double, kArmDynamicsParameters, 1>;
using ArmDynamicsRegressor = Eigen::Matrix<double, kArmJoints, kArmDynamicsParameters>;

/// "thigh.mx", "shin.Iyy", "yaw.armature", "shin.coulomb", "crank.moment", ...
std::string ArmDynamicsParameterName(int k);

/// The parameters m carries for the arm: its bodies' inertials (body_mass, body_ipos, body_iquat,
/// body_inertia, moved to the body's origin), its dofs' armature, damping and frictionloss, and the
/// crank's numeric (0 without one).
ArmDynamicsParameters ArmDynamicsParametersOf(const mjModel* m, const ModelArm& arm);

/// Y at d's kinematics (mj_kinematics done for the arm's joint positions), for the arm's model
/// joint velocities and accelerations (rad/s, rad/s^2). Gravity is m's (opt.gravity); the arm's
/// base is taken at rest. The Coulomb column is the sign of the joint's velocity (0 at 0).
ArmDynamicsRegressor ComputeArmDynamicsRegressor(const mjModel* m, const mjData* d, const ModelArm& arm,
                                                 const JointArray& velocity, const JointArray& acceleration);

}  // namespace dexmpc
