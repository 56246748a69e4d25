// The dynamics regressor (robot/arm_dynamics.h) against MuJoCo's inverse dynamics of the world model.
#include "dexmpc/robot/arm_dynamics.h"

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/world/world_variation.h"

#include <Eigen/Geometry>

namespace dexmpc {
namespace {

const std::string kWorld = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/world.xml";

// Random states of every arm well inside its ranges (off the joint limits, the fingertips off the
// floor, the object away), random velocities fast enough that Coulomb friction slides, random
// accelerations; Y(q, v, a) pi of each arm against mj_inverse less the crank's applied gravity.
// move_base: arm 2's base raised and tilted.
void ExpectRegressorMatchesInverseDynamics(const mjModel* m, const Platform& platform, unsigned seed, bool move_base) {
  DataPtr d = MakeData(m);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> yaw(-0.6, 0.6), thigh(0.2, 1.0), shin(1.3, 2.1), speed(0.5, 3.0), sign(-1, 1),
      accel(-40, 40);
  const ModelObject& object = platform.RequireObject("the test");
  const int n = platform.num_arms();
  for (int trial = 0; trial < 20; ++trial) {
    mj_resetData(m, d.get());
    if (move_base) {
      // arm 2's base moved and tilted by 0.1 rad
      const int mocap = platform.arm(2).base_mocap;
      d->mocap_pos[3 * mocap + 2] += 0.03;
      const Eigen::Quaterniond q = Eigen::Quaterniond(d->mocap_quat[4 * mocap], d->mocap_quat[4 * mocap + 1],
                                                      d->mocap_quat[4 * mocap + 2], d->mocap_quat[4 * mocap + 3]) *
                                   Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 0.5, 0).normalized()));
      d->mocap_quat[4 * mocap] = q.w(), d->mocap_quat[4 * mocap + 1] = q.x();
      d->mocap_quat[4 * mocap + 2] = q.y(), d->mocap_quat[4 * mocap + 3] = q.z();
    }
    d->qpos[object.qpos_adr] = 2.0;  // far from every arm
    std::vector<JointArray> velocity(n), acceleration(n);
    for (int i = 0; i < n; ++i) {
      const ModelArm& arm = platform.arm(i);
      const JointArray q = {yaw(rng), thigh(rng), shin(rng)};
      for (int j = 0; j < 3; ++j) {
        velocity[i][j] = speed(rng) * (sign(rng) > 0 ? 1 : -1);
        acceleration[i][j] = accel(rng);
        d->qpos[arm.qpos_adr[j]] = q[j];
        d->qvel[arm.dof_adr[j]] = velocity[i][j];
        d->qacc[arm.dof_adr[j]] = acceleration[i][j];
      }
    }
    mj_inverse(m, d.get());
    for (int i = 0; i < n; ++i) {
      const ModelArm& arm = platform.arm(i);
      const ArmDynamicsParameters pi = ArmDynamicsParametersOf(m, arm);
      const Eigen::Vector3d tau = ComputeArmDynamicsRegressor(m, d.get(), arm, velocity[i], acceleration[i]) * pi;
      const JointArray crank = CrankGravity(m, d.get(), arm);
      for (int j = 0; j < 3; ++j) {
        const double inverse = d->qfrc_inverse[arm.dof_adr[j]] - crank[j];
        // MuJoCo's Coulomb friction is a soft constraint: at these speeds it is within 1e-6 N m of
        // its full value
        EXPECT_NEAR(tau[j], inverse, 2e-6 + 1e-6 * std::abs(inverse)) << "arm " << i << " joint " << j << " trial " << trial;
      }
    }
  }
}

TEST(ArmDynamics, RegressorTimesParametersIsMujocosInverseDynamics) {
  const ModelPtr m = LoadModel(kWorld);
  const Platform platform(m.get(), kWorld);
  ExpectRegressorMatchesInverseDynamics(m.get(), platform, 3, false);
}

TEST(ArmDynamics, AlsoForLinksOffTheirAxesAndATiltedBase) {
  // centres of mass off the link, turned principal frames, a tilted base: every column counts
  const ModelPtr m = LoadModel(kWorld);
  const Platform platform(m.get(), kWorld);
  for (const ModelArm& arm : platform.arms()) {
    for (int k = 0; k < 3; ++k) {
      const int b = arm.body[k];
      m->body_ipos[3 * b + 1] += 0.004 * (k + 1);
      m->body_ipos[3 * b + 2] -= 0.003 * k;
      m->body_sameframe[b] = 0;
      const double q[4] = {0.96, 0.1, -0.2, 0.15};
      const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      for (int c = 0; c < 4; ++c) m->body_iquat[4 * b + c] = q[c] / n;
    }
  }
  ExpectRegressorMatchesInverseDynamics(m.get(), platform, 4, true);
}

TEST(ArmDynamics, ParametersNameTheirBodyAndJoint) {
  EXPECT_EQ(ArmDynamicsParameterName(0), "turntable.m");
  EXPECT_EQ(ArmDynamicsParameterName(kBodyParameters + 1), "thigh.mx");
  EXPECT_EQ(ArmDynamicsParameterName(2 * kBodyParameters + 5), "shin.Iyy");
  EXPECT_EQ(ArmDynamicsParameterName(kArmatureParameter), "yaw.armature");
  EXPECT_EQ(ArmDynamicsParameterName(kViscousParameter + 1), "thigh.viscous");
  EXPECT_EQ(ArmDynamicsParameterName(kCoulombParameter + 2), "shin.coulomb");
  EXPECT_EQ(ArmDynamicsParameterName(kCrankParameter), "crank.moment");
}

}  // namespace
}  // namespace dexmpc
