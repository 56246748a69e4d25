// The contacts' generalized force: the part of qfrc_constraint that contacts exert.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/core/contact_force.h"
#include "dexmpc/core/model.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

// A 0.5 kg box resting on the floor, and a pendulum that gravity holds against its joint limit.
constexpr char kModel[] = R"(
<mujoco>
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="box" pos="0 0 0.05">
      <freejoint/>
      <geom type="box" size="0.05 0.05 0.05" mass="0.5"/>
    </body>
    <body name="pendulum" pos="1 0 1">
      <joint name="hinge" type="hinge" axis="0 1 0" range="-10 10" limited="true"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.01" mass="0.2" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>)";

ModelPtr LoadTestModel() {
  const auto path = testing::TestTempPath("contact_force", ".xml");
  std::ofstream(path) << kModel;
  return LoadModel(path.string());
}

TEST(ContactGeneralizedForce, IsTheContactsShareOfTheConstraintForce) {
  const ModelPtr m = LoadTestModel();
  const DataPtr d = MakeData(m.get());
  for (int i = 0; i < 500; ++i) mj_step(m.get(), d.get());  // 1 s: both at rest
  mj_forward(m.get(), d.get());
  std::vector<mjtNum> qfrc(m->nv);
  ContactGeneralizedForce(m.get(), d.get(), qfrc.data());
  // the floor carries the box's weight along the free joint's z
  EXPECT_NEAR(qfrc[2], 0.5 * 9.81, 1e-3);
  EXPECT_NEAR(qfrc[0], 0.0, 1e-6);
  EXPECT_NEAR(qfrc[1], 0.0, 1e-6);
  // the joint limit holds the pendulum (in qfrc_constraint) but is not a contact
  const int hinge = m->jnt_dofadr[mj_name2id(m.get(), mjOBJ_JOINT, "hinge")];
  EXPECT_GT(std::abs(d->qfrc_constraint[hinge]), 0.1);
  EXPECT_EQ(qfrc[hinge], 0.0);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(qfrc[i], d->qfrc_constraint[i], 1e-9) << i;
}

TEST(ContactGeneralizedForce, IsZeroWithoutConstraints) {
  const ModelPtr m = LoadTestModel();
  const DataPtr d = MakeData(m.get());
  d->qpos[2] = 0.5;  // the box in the air, the pendulum off its limit
  mj_forward(m.get(), d.get());
  ASSERT_EQ(d->nefc, 0);
  std::vector<mjtNum> qfrc(m->nv, 1.0);
  ContactGeneralizedForce(m.get(), d.get(), qfrc.data());
  for (mjtNum f : qfrc) EXPECT_EQ(f, 0.0);
}

}  // namespace
}  // namespace dexmpc
