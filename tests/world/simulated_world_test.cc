// The simulated world: arms found, torques applied, bases moved at run time (mocap and the
// chain's root together), pushes that last their duration.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {
namespace {

const std::string kWorld = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/world.xml";

Eigen::Vector3d SitePos(const SimulatedWorld& world, int site) {
  return Eigen::Vector3d(world.data()->site_xpos + 3 * site);
}

TEST(SimulatedWorld, LoadsArmsAtHome) {
  SimulatedWorld world(kWorld);
  EXPECT_EQ(world.num_arms(), 4);
  EXPECT_DOUBLE_EQ(world.timestep(), 0.001);
  EXPECT_DOUBLE_EQ(world.time(), 0);
  const int key = mj_name2id(world.model(), mjOBJ_KEY, "home");
  ASSERT_GE(key, 0);
  for (int i = 0; i < 4; ++i) {
    const JointArray q = world.ArmPositions(i);
    for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(q[j], world.model()->key_qpos[key * world.model()->nq + 3 * i + j]);
  }
}

TEST(SimulatedWorld, BadModelsNameTheProblem) {
  EXPECT_THROW(SimulatedWorld("/nonexistent/world.xml"), InputError);
  // the planning task model has arms too; a model without arms is refused
  const std::string no_arms = testing::TempDir() + "/no_arms.xml";
  FILE* f = std::fopen(no_arms.c_str(), "w");
  std::fputs("<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>", f);
  std::fclose(f);
  EXPECT_THROW(SimulatedWorld{no_arms}, InputError);
}

TEST(SimulatedWorld, TorquesReachTheMotors) {
  SimulatedWorld world(kWorld);
  world.SetArmTorques(2, {0.1, -0.2, 0.3});
  const WorldArm& arm = world.arm(2);
  EXPECT_DOUBLE_EQ(world.data()->ctrl[arm.actuator[0]], 0.1);
  EXPECT_DOUBLE_EQ(world.data()->ctrl[arm.actuator[1]], -0.2);
  EXPECT_DOUBLE_EQ(world.data()->ctrl[arm.actuator[2]], 0.3);
  // a yaw torque turns the yaw joint that way
  world.SetArmTorques(2, {0.05, 0, 0});
  for (int k = 0; k < 20; ++k) world.Step();
  EXPECT_GT(world.ArmVelocities(2)[0], 0.1);
  EXPECT_NEAR(world.time(), 0.02, 1e-12);
}

TEST(SimulatedWorld, StandingStillTimeGoesOnAndNothingMoves) {
  SimulatedWorld world(kWorld);
  const std::vector<double> qpos(world.data()->qpos, world.data()->qpos + world.model()->nq);
  world.SetArmTorques(2, {0.1, -0.2, 0.3});
  for (int k = 0; k < 50; ++k) world.StandStill();
  EXPECT_NEAR(world.time(), 0.05, 1e-12);
  for (int i = 0; i < world.model()->nq; ++i) EXPECT_EQ(world.data()->qpos[i], qpos[i]) << i;
  world.Step();  // the torques act once it steps
  EXPECT_NE(world.ArmVelocities(2)[0], 0.0);
}

TEST(SimulatedWorld, MovingABaseMovesTheArm) {
  SimulatedWorld world(kWorld);
  const int arm = 1;
  const int tip = world.arm(arm).tip_site;
  const int base = world.arm(arm).base_body;
  const Eigen::Vector3d tip0 = SitePos(world, tip);
  const Eigen::Vector3d other_tip0 = SitePos(world, world.arm(0).tip_site);
  EXPECT_TRUE(world.arm(arm).turntable_on_base);  // the platform models hang the arm from its base
  const Eigen::Vector3d base0(world.data()->xpos + 3 * base);
  const double* q0 = world.data()->xquat + 4 * base;
  const Eigen::Quaterniond quat0(q0[0], q0[1], q0[2], q0[3]);
  const JointArray joints0 = world.ArmPositions(arm);

  // translate by 3 cm and turn by 10 degrees about the vertical
  const Eigen::Vector3d offset(0.03, -0.02, 0.01);
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitZ()));
  world.MoveBase(arm, base0 + offset, turn * quat0);
  const Eigen::Vector3d expected = base0 + offset + turn * (tip0 - base0);
  EXPECT_LT((SitePos(world, tip) - expected).norm(), 1e-9);
  EXPECT_LT((Eigen::Vector3d(world.data()->xpos + 3 * base) - (base0 + offset)).norm(), 1e-12);
  EXPECT_LT((Eigen::Vector3d(world.data()->xpos + 3 * world.arm(arm).turntable_body) - (base0 + offset)).norm(), 1e-12);
  EXPECT_EQ(world.ArmPositions(arm), joints0);

  // the dynamics use the new pose: the arm held still stays at the moved place
  world.SetArmTorques(arm, {0, 0, 0});
  mjData* d = world.mutable_data();
  for (int k = 0; k < 5; ++k) {
    world.SetArmState(arm, joints0, {0, 0, 0});
    world.Step();
  }
  mj_forward(world.model(), d);
  EXPECT_LT((SitePos(world, tip) - expected).norm(), 1e-3);
  // other arms did not move
  EXPECT_LT((SitePos(world, world.arm(0).tip_site) - other_tip0).norm(), 1e-3);

  // a reset keeps the moved base
  world.Reset();
  EXPECT_LT((Eigen::Vector3d(world.data()->xpos + 3 * base) - (base0 + offset)).norm(), 1e-12);
  EXPECT_LT((SitePos(world, tip) - expected).norm(), 1e-9);
}

// One arm whose chain is a child of the world at the base's pose (not of the base): moving the
// base must also move the turntable's body_pos/body_quat.
constexpr char kWorldChildArm[] = R"(
<mujoco>
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.001"/>
  <worldbody>
    <body name="arm0_base" mocap="true" pos="0.2 0 0" euler="0 0 180"/>
    <body name="arm0_turntable" pos="0.2 0 0" euler="0 0 180">
      <joint name="arm0_yaw" axis="0 0 1" range="-60 60" armature="1e-4"/>
      <geom type="box" size="0.02 0.02 0.05" pos="0 0 0.05" mass="0.05"/>
      <body name="arm0_thigh" pos="0 0 0.16">
        <joint name="arm0_thigh" axis="0 -1 0" range="-40 100" armature="1e-4"/>
        <geom type="capsule" fromto="0 0 0 0.14 0 0" size="0.008" mass="0.05"/>
        <body name="arm0_shin" pos="0.14 0 0">
          <joint name="arm0_shin" axis="0 1 0" range="0 170" armature="1e-4"/>
          <geom type="capsule" fromto="0 0 0 0.14 0 0" size="0.006" mass="0.05"/>
          <site name="arm0_tip" pos="0.14 0 0.03"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="arm0_yaw" joint="arm0_yaw"/>
    <motor name="arm0_thigh" joint="arm0_thigh"/>
    <motor name="arm0_shin" joint="arm0_shin"/>
  </actuator>
</mujoco>)";

TEST(SimulatedWorld, MovesABaseWhoseArmIsAChildOfTheWorld) {
  const std::string path = testing::TempDir() + "/world_child_arm.xml";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(kWorldChildArm, f);
  std::fclose(f);
  SimulatedWorld world(path);
  ASSERT_EQ(world.num_arms(), 1);
  EXPECT_FALSE(world.arm(0).turntable_on_base);
  const int tip = world.arm(0).tip_site;
  const Eigen::Vector3d tip0 = SitePos(world, tip);
  const Eigen::Vector3d base0(0.2, 0, 0);
  const Eigen::Quaterniond quat0(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d offset(-0.01, 0.04, 0.0);
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitZ()));
  world.MoveBase(0, base0 + offset, turn * quat0);
  EXPECT_LT((SitePos(world, tip) - (base0 + offset + turn * (tip0 - base0))).norm(), 1e-9);
  const int turntable = world.arm(0).turntable_body;
  EXPECT_LT((Eigen::Vector3d(world.data()->xpos + 3 * turntable) - (base0 + offset)).norm(), 1e-12);
}

TEST(SimulatedWorld, PushLastsItsDuration) {
  SimulatedWorld world(kWorld);
  mjData* d = world.mutable_data();
  const int object = mj_name2id(world.model(), mjOBJ_BODY, "object");
  ASSERT_GE(object, 0);
  // move the object clear of the fingers
  const int joint = mj_name2id(world.model(), mjOBJ_JOINT, "object");
  d->qpos[world.model()->jnt_qposadr[joint]] = 1.0;
  mj_forward(world.model(), d);
  world.Push(object, Eigen::Vector3d(0, 0, 4.0), Eigen::Vector3d::Zero(), 0.010);
  EXPECT_TRUE(world.pushing(object));
  int pushed_steps = 0;
  for (int k = 0; k < 30; ++k) {
    world.Step();
    if (d->xfrc_applied[6 * object + 2] != 0) ++pushed_steps;
    if (k == 9) {
      // 4 N up on 0.2 kg for 10 ms: net 2.04 N, ~0.10 m/s up
      EXPECT_NEAR(d->qvel[world.model()->jnt_dofadr[joint] + 2], 0.102, 0.01);
    }
  }
  EXPECT_EQ(pushed_steps, 10);
  EXPECT_FALSE(world.pushing(object));
  EXPECT_EQ(d->xfrc_applied[6 * object + 2], 0);
}

}  // namespace
}  // namespace dexmpc
