// The model <-> Phantom joint transform: round trips, power conservation, and agreement with the
// world model's geometry (a fingertip placed by MuJoCo from model joints equals the Phantom's own
// forward kinematics of the converted angles).
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "dexmpc/core/model.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

const std::string kWorld = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/world.xml";

JointArray RandomJoints(std::mt19937* rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(*rng), u(*rng), u(*rng)};
}

Eigen::Vector3d Vec(const JointArray& a) { return {a[0], a[1], a[2]}; }

TEST(PhantomKinematics, PaperConvention) {
  // model shin = Phantom shin + Phantom thigh
  const JointArray theta = ToModelJoints(JointArray{0.1, 0.4, 1.2});
  EXPECT_DOUBLE_EQ(theta[0], 0.1);
  EXPECT_DOUBLE_EQ(theta[1], 0.4);
  EXPECT_DOUBLE_EQ(theta[2], 1.6);
  const JointArray tau = ToModelTorques(JointArray{1.0, 2.0, 0.5});
  EXPECT_DOUBLE_EQ(tau[0], 1.0);
  EXPECT_DOUBLE_EQ(tau[1], 1.5);
  EXPECT_DOUBLE_EQ(tau[2], 0.5);
}

TEST(PhantomKinematics, RoundTrips) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 1000; ++trial) {
    const JointArray p = RandomJoints(&rng, 3.0);
    const JointArray back = ToPhantomJoints(ToModelJoints(p));
    const JointArray back_torque = ToPhantomTorques(ToModelTorques(p));
    const JointArray forth = ToModelJoints(ToPhantomJoints(p));
    const Eigen::Vector3d back_eigen = ToPhantomJoints(ToModelJoints(Vec(p)));
    const Eigen::Vector3d torque_eigen = ToModelTorques(ToPhantomTorques(Vec(p)));
    for (int j = 0; j < kArmJoints; ++j) {
      EXPECT_NEAR(back[j], p[j], 1e-12);
      EXPECT_NEAR(back_torque[j], p[j], 1e-12);
      EXPECT_NEAR(forth[j], p[j], 1e-12);
      EXPECT_NEAR(back_eigen[j], p[j], 1e-12);
      EXPECT_NEAR(torque_eigen[j], p[j], 1e-12);
    }
  }
}

TEST(PhantomKinematics, MatchesMatrixForm) {
  const Eigen::Matrix3d t = ModelFromPhantomMatrix();
  std::mt19937 rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d p = Vec(RandomJoints(&rng, 2.0));
    EXPECT_LT((ToModelJoints(p) - t * p).norm(), 1e-12);
    EXPECT_LT((ToPhantomJoints(p) - t.inverse() * p).norm(), 1e-12);
    EXPECT_LT((ToPhantomTorques(p) - t.transpose() * p).norm(), 1e-12);
    EXPECT_LT((ToModelTorques(p) - t.transpose().inverse() * p).norm(), 1e-12);
  }
}

TEST(PhantomKinematics, TorqueTransformConservesPower) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 1000; ++trial) {
    const JointArray p_dot = RandomJoints(&rng, 5.0);
    const JointArray tau_p = RandomJoints(&rng, 1.4);
    const JointArray theta_dot = ToModelJoints(p_dot);
    const JointArray tau_m = ToModelTorques(tau_p);
    const double power_p = Vec(tau_p).dot(Vec(p_dot));
    EXPECT_NEAR(Vec(tau_m).dot(Vec(theta_dot)), power_p, 1e-12);
    // and the other direction
    const JointArray tau_m2 = RandomJoints(&rng, 1.4);
    EXPECT_NEAR(Vec(ToPhantomTorques(tau_m2)).dot(Vec(p_dot)), Vec(tau_m2).dot(Vec(theta_dot)), 1e-12);
  }
}

// The Phantom's forward kinematics in its own joints: the shin's orientation depends on p3 only
// (the parallel linkage), p3 = angle of the shin below the horizontal.
Eigen::Vector3d PhantomTip(const mjModel* m, const mjData* d, int arm, const JointArray& p) {
  const std::string prefix = "arm" + std::to_string(arm) + "_";
  const int turntable = mj_name2id(m, mjOBJ_BODY, (prefix + "turntable").c_str());
  const int thigh = mj_name2id(m, mjOBJ_BODY, (prefix + "thigh").c_str());
  const int shin = mj_name2id(m, mjOBJ_BODY, (prefix + "shin").c_str());
  const int tip = mj_name2id(m, mjOBJ_SITE, (prefix + "tip").c_str());
  const double height = m->body_pos[3 * thigh + 2];
  const double l1 = m->body_pos[3 * shin];
  const double l2 = m->site_pos[3 * tip];
  const double finger = m->site_pos[3 * tip + 2];
  const double x = l1 * std::cos(p[1]) + l2 * std::cos(p[2]) + finger * std::sin(p[2]);
  const double z = l1 * std::sin(p[1]) - l2 * std::sin(p[2]) + finger * std::cos(p[2]);
  // the turntable's mount: its parent's frame (the world or the base) and its offset in it
  const int parent = m->body_parentid[turntable];
  const double* pq = d->xquat + 4 * parent;
  const double* q = m->body_quat + 4 * turntable;
  const Eigen::Quaterniond parent_quat(pq[0], pq[1], pq[2], pq[3]);
  const Eigen::Vector3d base_pos =
      Eigen::Vector3d(d->xpos + 3 * parent) + parent_quat * Eigen::Vector3d(m->body_pos + 3 * turntable);
  const Eigen::Quaterniond base_quat = parent_quat * Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  const Eigen::Vector3d in_base = Eigen::AngleAxisd(p[0], Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(x, 0, height + z);
  return base_pos + base_quat * in_base;
}

TEST(PhantomKinematics, FingertipFromModelJointsEqualsPhantomGeometry) {
  ModelPtr m = LoadModel(kWorld);
  DataPtr d = MakeData(m.get());
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int arm = 0; arm < 4; ++arm) {
    const std::string prefix = "arm" + std::to_string(arm) + "_";
    const int tip = mj_name2id(m.get(), mjOBJ_SITE, (prefix + "tip").c_str());
    const int shin = mj_name2id(m.get(), mjOBJ_BODY, (prefix + "shin").c_str());
    const int qadr = m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, (prefix + "yaw").c_str())];
    for (int trial = 0; trial < 50; ++trial) {
      const JointArray p = {0.8 * u(rng), 0.5 + 0.8 * u(rng), 1.2 + 0.8 * u(rng)};
      const JointArray theta = ToModelJoints(p);
      for (int j = 0; j < 3; ++j) d->qpos[qadr + j] = theta[j];
      mj_kinematics(m.get(), d.get());
      const Eigen::Vector3d mujoco_tip(d->site_xpos + 3 * tip);
      EXPECT_LT((mujoco_tip - PhantomTip(m.get(), d.get(), arm, p)).norm(), 1e-12) << "arm " << arm;
      // the shin's orientation does not depend on the Phantom thigh (parallel linkage)
      const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> shin_before(d->xmat + 9 * shin);
      const JointArray theta2 = ToModelJoints(JointArray{p[0], p[1] + 0.3, p[2]});
      for (int j = 0; j < 3; ++j) d->qpos[qadr + j] = theta2[j];
      mj_kinematics(m.get(), d.get());
      const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> shin_after(d->xmat + 9 * shin);
      EXPECT_LT((shin_after - shin_before).norm(), 1e-12);
    }
  }
}

}  // namespace
}  // namespace dexmpc
