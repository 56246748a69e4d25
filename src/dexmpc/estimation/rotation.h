/// \file
/// Small rotation helpers of the estimators: the exponential and logarithm maps between rotation
/// vectors and unit quaternions, skew matrices, and conversion to MuJoCo's (w, x, y, z) order.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dexmpc {

/// [v]x: the matrix with [v]x a = v x a.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

/// The rotation by |v| radians about v / |v|, as a unit quaternion.
inline Eigen::Quaterniond ExpMap(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

/// The rotation vector (axis times angle, angle in [0, pi]) of a unit quaternion.
inline Eigen::Vector3d LogMap(const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond u = q.w() < 0.0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
  const double s = u.vec().norm();
  if (s < 1e-12) return 2.0 * u.vec();
  return (2.0 * std::atan2(s, u.w()) / s) * u.vec();
}

/// The angle (rad, in [0, pi]) of the rotation from a to b.
inline double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return LogMap(b * a.conjugate()).norm();
}

/// A quaternion from MuJoCo's (w, x, y, z) array, and back (with w >= 0).
inline Eigen::Quaterniond QuatFromMj(const double* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }
inline void QuatToMj(const Eigen::Quaterniond& q, double* out) {
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  out[0] = sign * q.w();
  out[1] = sign * q.x();
  out[2] = sign * q.y();
  out[3] = sign * q.z();
}

}  // namespace dexmpc
