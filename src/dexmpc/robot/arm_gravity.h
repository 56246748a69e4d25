/// \file
/// An arm's gravity beyond its model's.
///
/// The planning model's Phantoms are counterbalanced exactly (their links' centres of mass put the
/// gravity torques at zero); a real Phantom's links are only nearly so, a few hundredths of a N m
/// at the joints. Nothing in the loop minds that but the held object's mass, which is read from the
/// torques the arms apply (estimation/held_object_mass.h): 0.2 N of the arms' own weight read as
/// 20 g more object. The calibration run measures it (calibration/arm_gravity_fit.h) and
/// AddArmGravityMoments puts it into the planning model, whose gravity torques then include it.
///
/// The model: the first mass moments (mass times centre of mass, kg m) that the thigh and the shin
/// carry beyond the model's, each in its body's frame along x (the link) and z (across it, in the
/// arm's plane of motion). Along the joints' axes (y) a moment makes no torque about them; the
/// shin's mass at its joint is a thigh moment along x. So four numbers per arm: thigh x, thigh z,
/// shin x, shin z. The torques that hold them against gravity are linear in them: tau = Y(q) p.
#pragma once

#include <array>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "dexmpc/core/platform.h"

namespace dexmpc {

inline constexpr int kArmGravityMoments = 4;
using ArmGravityMoments = std::array<double, kArmGravityMoments>;  ///< kg m: thigh x, z; shin x, z
using ArmGravityRegressor = Eigen::Matrix<double, 3, kArmGravityMoments>;

/// Y(q) of the arm at d's configuration (mj_kinematics done): row j is the torque at the arm's
/// model joint j (yaw, thigh, shin) that holds a unit moment of column k against m's gravity,
/// as mj_rne's gravity torques count it. jacobian: scratch of 3 nv.
void ComputeArmGravityRegressor(const mjModel* m, const mjData* d, const ModelArm& arm, double* jacobian,
                                ArmGravityRegressor* y);

/// Adds the moments to the thigh's and shin's centres of mass in m (each moves by moment / mass),
/// so that m's gravity torques include them. Throws InputError when a link is massless.
void AddArmGravityMoments(mjModel* m, const ModelArm& arm, const ArmGravityMoments& moments, const std::string& path);

}  // namespace dexmpc
