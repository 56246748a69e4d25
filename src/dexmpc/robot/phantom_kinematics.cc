#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {

Eigen::Matrix3d ModelFromPhantomMatrix() {
  Eigen::Matrix3d t;
  t << 1, 0, 0,
       0, 1, 0,
       0, 1, 1;
  return t;
}

JointArray ToModelJoints(const JointArray& p) { return {p[0], p[1], p[2] + p[1]}; }

JointArray ToPhantomJoints(const JointArray& q) { return {q[0], q[1], q[2] - q[1]}; }

JointArray ToModelTorques(const JointArray& tau) { return {tau[0], tau[1] - tau[2], tau[2]}; }

JointArray ToPhantomTorques(const JointArray& tau) { return {tau[0], tau[1] + tau[2], tau[2]}; }

Eigen::Vector3d ToModelJoints(const Eigen::Vector3d& p) { return {p[0], p[1], p[2] + p[1]}; }

Eigen::Vector3d ToPhantomJoints(const Eigen::Vector3d& q) { return {q[0], q[1], q[2] - q[1]}; }

Eigen::Vector3d ToModelTorques(const Eigen::Vector3d& tau) { return {tau[0], tau[1] - tau[2], tau[2]}; }

Eigen::Vector3d ToPhantomTorques(const Eigen::Vector3d& tau) { return {tau[0], tau[1] + tau[2], tau[2]}; }

}  // namespace dexmpc
