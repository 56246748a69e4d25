#include "dexmpc/robot/arm_dynamics.h"

#include <Eigen/Geometry>

namespace dexmpc {
namespace {

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;
using Block = Eigen::Matrix<double, 3, kBodyParameters>;

Matrix3 Skew(const Vector3& v) {
  Matrix3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// L(v) with I v = L(v) (xx, yy, zz, xy, xz, yz)
Eigen::Matrix<double, 3, 6> InertiaTimes(const Vector3& v) {
  Eigen::Matrix<double, 3, 6> l;
  l << v.x(), 0, 0, v.y(), v.z(), 0,
       0, v.y(), 0, v.x(), 0, v.z(),
       0, 0, v.z(), 0, v.x(), v.y();
  return l;
}

Matrix3 Rotation(const mjtNum* xmat) { return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(xmat); }

}  // namespace

std::string ArmDynamicsParameterName(int k) {
  static const char* kBodies[] = {"turntable", "thigh", "shin"};
  static const char* kBody[] = {"m", "mx", "my", "mz", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"};
  static const char* kJoints[] = {"yaw", "thigh", "shin"};
  if (k < 0 || k >= kArmDynamicsParameters) return "?";
  if (k < kArmatureParameter) return std::string(kBodies[k / kBodyParameters]) + "." + kBody[k % kBodyParameters];
  if (k == kCrankParameter) return "crank.moment";
  static const char* kKinds[] = {"armature", "viscous", "coulomb"};
  const int j = (k - kArmatureParameter) % kArmJoints, kind = (k - kArmatureParameter) / kArmJoints;
  return std::string(kJoints[j]) + "." + kKinds[kind];
}

ArmDynamicsParameters ArmDynamicsParametersOf(const mjModel* m, const ModelArm& arm) {
  ArmDynamicsParameters pi = ArmDynamicsParameters::Zero();
  for (int k = 0; k < kArmJoints; ++k) {
    const int b = arm.body[k];
    const double mass = m->body_mass[b];
    const Vector3 c = Eigen::Map<const Vector3>(m->body_ipos + 3 * b);
    const mjtNum* q = m->body_iquat + 4 * b;
    const Matrix3 r = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    const Matrix3 at_com = r * Eigen::Map<const Vector3>(m->body_inertia + 3 * b).asDiagonal() * r.transpose();
    const Matrix3 at_origin = at_com + mass * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
    double* p = pi.data() + kBodyParameters * k;
    p[0] = mass;
    p[1] = mass * c.x(), p[2] = mass * c.y(), p[3] = mass * c.z();
    p[4] = at_origin(0, 0), p[5] = at_origin(1, 1), p[6] = at_origin(2, 2);
    p[7] = at_origin(0, 1), p[8] = at_origin(0, 2), p[9] = at_origin(1, 2);
    const int dof = arm.dof_adr[k];
    pi[kArmatureParameter + k] = m->dof_armature[dof];
    pi[kViscousParameter + k] = m->dof_damping[dof];
    pi[kCoulombParameter + k] = m->dof_frictionloss[dof];
  }
  if (arm.crank_numeric >= 0) pi[kCrankParameter] = m->numeric_data[m->numeric_adr[arm.crank_numeric]];
  return pi;
}

ArmDynamicsRegressor ComputeArmDynamicsRegressor(const mjModel* m, const mjData* d, const ModelArm& arm,
                                                 const JointArray& velocity, const JointArray& acceleration) {
  // forward: each body's angular velocity and acceleration and its origin's linear acceleration
  // (world frame), gravity as an upward acceleration of the resting base
  std::array<Vector3, kArmJoints> omega, alpha, accel, origin, axis, anchor;
  std::array<Matrix3, kArmJoints> rotation;
  Vector3 w = Vector3::Zero(), dw = Vector3::Zero();
  Vector3 a = -Vector3(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  Vector3 previous = Eigen::Map<const Vector3>(d->xpos + 3 * m->body_parentid[arm.body[0]]);
  for (int k = 0; k < kArmJoints; ++k) {
    const int b = arm.body[k], joint = arm.joint[k];
    origin[k] = Eigen::Map<const Vector3>(d->xpos + 3 * b);
    rotation[k] = Rotation(d->xmat + 9 * b);
    axis[k] = Eigen::Map<const Vector3>(d->xaxis + 3 * joint);
    anchor[k] = Eigen::Map<const Vector3>(d->xanchor + 3 * joint);
    // the anchor as a point of the parent, then the body turning about it
    const Vector3 to_anchor = anchor[k] - previous;
    const Vector3 a_anchor = a + dw.cross(to_anchor) + w.cross(w.cross(to_anchor));
    const Vector3 w_parent = w;
    w = w_parent + axis[k] * velocity[k];
    dw = dw + axis[k] * acceleration[k] + w_parent.cross(axis[k] * velocity[k]);
    const Vector3 to_origin = origin[k] - anchor[k];
    a = a_anchor + dw.cross(to_origin) + w.cross(w.cross(to_origin));
    omega[k] = w, alpha[k] = dw, accel[k] = a;
    previous = origin[k];
  }
  // each body's force and moment about its origin, linear in its 10 parameters
  std::array<Block, kArmJoints> force, moment;
  for (int k = 0; k < kArmJoints; ++k) {
    const Matrix3& r = rotation[k];
    force[k].setZero();
    moment[k].setZero();
    force[k].col(0) = accel[k];
    force[k].middleCols<3>(1) = (Skew(alpha[k]) + Skew(omega[k]) * Skew(omega[k])) * r;
    moment[k].middleCols<3>(1) = -Skew(accel[k]) * r;
    moment[k].rightCols<6>() = r * InertiaTimes(r.transpose() * alpha[k]) +
                               Skew(omega[k]) * r * InertiaTimes(r.transpose() * omega[k]);
  }
  ArmDynamicsRegressor y = ArmDynamicsRegressor::Zero();
  for (int j = 0; j < kArmJoints; ++j) {
    for (int k = j; k < kArmJoints; ++k) {
      const Block about_joint = moment[k] + Skew(origin[k] - anchor[j]) * force[k];
      y.block<1, kBodyParameters>(j, kBodyParameters * k) = axis[j].transpose() * about_joint;
    }
    y(j, kArmatureParameter + j) = acceleration[j];
    y(j, kViscousParameter + j) = velocity[j];
    y(j, kCoulombParameter + j) = velocity[j] > 0 ? 1.0 : velocity[j] < 0 ? -1.0 : 0.0;
    // the crank: every joint turns it; gravity's pull on it is z_j . (G x g), the motors hold it
    const Vector3 gravity(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
    y(j, kCrankParameter) = -axis[j].dot(rotation[2].col(0).cross(gravity));
  }
  return y;
}

}  // namespace dexmpc
