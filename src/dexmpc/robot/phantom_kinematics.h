/// \file
/// The transform between the model's arm joints and the Phantom's own joints.
///
/// Model joints θ = (yaw, thigh, shin relative to the thigh) form a serial chain. The Phantom
/// drives its shin from a motor on the base through a parallel linkage, so its encoder reads the
/// shin against the base: p = (yaw, thigh, shin against the base). With the model's axes (thigh
/// about -y, shin about +y of the turntable frame) the shin's elevation above the turntable's
/// horizontal is θ2 - θ3 = -p3: p3 is the shin's angle below the horizontal.
///
/// ```
///   θ = T p,  T = [1 0 0; 0 1 0; 0 1 1]       θ3 = p3 + p2 ("model shin = Phantom shin + thigh")
///   p = T⁻¹ θ                                 p3 = θ3 - θ2
/// ```
///
/// Velocities and accelerations map like positions. Torques map by conservation of power
/// (τmᵀ θ̇ = τpᵀ ṗ):
///
/// ```
///   τp = Tᵀ τm  = (τm1, τm2 + τm3, τm3)
///   τm = T⁻ᵀ τp = (τp1, τp2 - τp3, τp3)
/// ```
#pragma once

#include <Eigen/Core>

#include "dexmpc/core/arm_joints.h"

namespace dexmpc {

/// T: model joints from Phantom joints (θ = T p, θ̇ = T ṗ).
Eigen::Matrix3d ModelFromPhantomMatrix();

/// Positions or velocities: Phantom -> model (θ = T p) and model -> Phantom (p = T⁻¹ θ).
Eigen::Vector3d ToModelJoints(const Eigen::Vector3d& phantom);
Eigen::Vector3d ToPhantomJoints(const Eigen::Vector3d& model);
JointArray ToModelJoints(const JointArray& phantom);
JointArray ToPhantomJoints(const JointArray& model);

/// Joint torques: Phantom -> model (τm = T⁻ᵀ τp) and model -> Phantom (τp = Tᵀ τm).
Eigen::Vector3d ToModelTorques(const Eigen::Vector3d& phantom);
Eigen::Vector3d ToPhantomTorques(const Eigen::Vector3d& model);
JointArray ToModelTorques(const JointArray& phantom);
JointArray ToPhantomTorques(const JointArray& model);

}  // namespace dexmpc
