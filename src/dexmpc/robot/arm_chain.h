/// \file
/// The kinematic chain of one Phantom arm, read from a model, and its forward kinematics templated
/// on the scalar type (double, or ceres::Jet for automatic derivatives, in kinematic calibration).
///
/// The chain, as the model generator writes it: the base (a mocap body arm{i}_base at its pose in
/// the world) -> arm{i}_turntable (hinge arm{i}_yaw) -> arm{i}_thigh (hinge arm{i}_thigh) ->
/// arm{i}_shin (hinge arm{i}_shin), and on the shin the fingertip (site arm{i}_tip) and its marker
/// (site arm{i}_tip_marker). Each body has its offset from its parent (body_pos, body_quat) and one
/// hinge with an axis and an anchor in its own frame, as in MuJoCo's mj_kinematics.
///
/// The base correction is what calibration fits of the arm's mounting: the turntable's frame is
/// moved by `offset` (in the base frame) and tilted by Rx(tilt_x) Ry(tilt_y) (about the base's x
/// and y axes) before its model offset. A rotation about the base's z axis is not part of it: it is
/// the same motion as the yaw encoder's offset.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "dexmpc/core/arm_joints.h"
#include "dexmpc/core/platform.h"

namespace dexmpc {

struct ArmChainLink {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();   ///< offset from the parent's frame
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< the hinge's unit axis, own frame
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero(); ///< the hinge's anchor, own frame
};

struct ArmChain {
  ModelArm arm;  ///< the arm's elements in the model (core/platform.h)
  Eigen::Vector3d base_pos = Eigen::Vector3d::Zero();    ///< the base's pose in the world: the model's
  Eigen::Matrix3d base_rot = Eigen::Matrix3d::Identity(); ///< mocap pose until set otherwise
  std::array<ArmChainLink, kArmJoints> link;  ///< turntable, thigh, shin
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();         ///< site arm{i}_tip, shin frame
  Eigen::Vector3d tip_marker = Eigen::Vector3d::Zero();  ///< site arm{i}_tip_marker, shin frame
};

/// The chain of an arm of model m (path names the file in errors). Throws InputError when the arm
/// has no tip marker or its turntable does not hang from its base.
ArmChain ReadArmChain(const mjModel* m, const ModelArm& arm, const std::string& path);

/// The chains of all of the platform's arms in m (the platform's model or a copy of it; ReadArmChain's
/// errors name the platform's file).
std::vector<ArmChain> ReadArmChains(const mjModel* m, const Platform& platform);

template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;

/// The rotation by angle about a fixed unit axis (Rodrigues), smooth in the angle.
template <typename T>
Matrix3<T> AxisRotation(const Eigen::Vector3d& axis, const T& angle) {
  const T c = cos(angle), s = sin(angle);
  Matrix3<T> k;
  k << T(0), T(-axis.z()), T(axis.y()), T(axis.z()), T(0), T(-axis.x()), T(-axis.y()), T(axis.x()), T(0);
  return Matrix3<T>::Identity() * c + k * s + (axis * axis.transpose()).template cast<T>() * (T(1) - c);
}

/// The mounting correction of an arm's turntable (see the file comment); zero: the model's.
template <typename T>
struct BaseCorrection {
  Vector3<T> offset = Vector3<T>::Zero();
  T tilt_x = T(0), tilt_y = T(0);
};

/// The world position of a point given in the shin's frame, at model joints theta (rad).
template <typename T>
Vector3<T> ShinPointInWorld(const ArmChain& chain, const BaseCorrection<T>& base, const T theta[kArmJoints],
                            const Vector3<T>& point) {
  Matrix3<T> r = chain.base_rot.cast<T>();
  Vector3<T> p = chain.base_pos.cast<T>() + r * base.offset;
  r = r * AxisRotation<T>(Eigen::Vector3d::UnitX(), base.tilt_x) * AxisRotation<T>(Eigen::Vector3d::UnitY(), base.tilt_y);
  for (int k = 0; k < kArmJoints; ++k) {
    const ArmChainLink& link = chain.link[k];
    p = p + r * link.pos.cast<T>();
    r = r * link.rot.cast<T>();
    // a hinge turns the body about its anchor: the anchor stays where it was
    const Vector3<T> anchor = p + r * link.anchor.cast<T>();
    r = r * AxisRotation<T>(link.axis, theta[k]);
    p = anchor - r * link.anchor.cast<T>();
  }
  return p + r * point;
}

}  // namespace dexmpc
