// A world whose object and friction differ from its model's: the numbers that change, the ones
// that do not, the physics that follows, and the errors.
#include "dexmpc/world/world_variation.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {
namespace {

using ::testing::HasSubstr;

const std::string kWorld = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/world.xml";

int Id(const mjModel* m, mjtObj type, const char* name) { return mj_name2id(m, type, name); }

TEST(WorldVariation, NoneLeavesTheModelAsLoaded) {
  SimulatedWorld plain(kWorld), varied(kWorld, WorldVariation{});
  const int object = Id(plain.model(), mjOBJ_BODY, "object");
  EXPECT_EQ(varied.model()->body_mass[object], plain.model()->body_mass[object]);
  EXPECT_TRUE(WorldVariation{}.empty());
}

TEST(WorldVariation, MassScalesTheInertiaAndTheSubtree) {
  SimulatedWorld plain(kWorld);
  WorldVariation v;
  v.object_mass = 0.3;
  SimulatedWorld world(kWorld, v);
  const mjModel* m = world.model();
  const int object = Id(m, mjOBJ_BODY, "object");
  EXPECT_DOUBLE_EQ(m->body_mass[object], 0.3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(m->body_inertia[3 * object + k], 1.5 * plain.model()->body_inertia[3 * object + k], 1e-15);
  }
  EXPECT_DOUBLE_EQ(m->body_subtreemass[object], 0.3);
  EXPECT_NEAR(m->body_subtreemass[0] - plain.model()->body_subtreemass[0], 0.1, 1e-12);
}

TEST(WorldVariation, RadiusGrowsEveryObjectGeomAndItsInertia) {
  SimulatedWorld plain(kWorld);
  WorldVariation v;
  v.object_radius_delta = 0.003;
  SimulatedWorld world(kWorld, v);
  const mjModel* m = world.model();
  const mjModel* p = plain.model();
  for (const char* name : {"object_body", "object_side", "object_lip"}) {
    const int g = Id(m, mjOBJ_GEOM, name);
    EXPECT_NEAR(m->geom_size[3 * g], p->geom_size[3 * g] + 0.003, 1e-15) << name;
    EXPECT_EQ(m->geom_size[3 * g + 1], p->geom_size[3 * g + 1]) << name;
    EXPECT_GT(m->geom_rbound[g], p->geom_rbound[g]) << name;
  }
  const int object = Id(m, mjOBJ_BODY, "object");
  // a solid cylinder's axial inertia grows with r^2: (38/35)^2
  EXPECT_NEAR(m->body_inertia[3 * object + 2] / p->body_inertia[3 * object + 2], (0.038 * 0.038) / (0.035 * 0.035), 1e-12);
  EXPECT_EQ(m->body_mass[object], p->body_mass[object]);
  // the other geoms keep their sizes
  const int tip = Id(m, mjOBJ_GEOM, "arm0_tip");
  EXPECT_EQ(m->geom_size[3 * tip], p->geom_size[3 * tip]);
}

TEST(WorldVariation, FrictionChangesTheFingertipPairsOnly) {
  SimulatedWorld plain(kWorld);
  WorldVariation v;
  v.fingertip_friction = 0.9;
  SimulatedWorld world(kWorld, v);
  const mjModel* m = world.model();
  int tip_pairs = 0;
  for (int p = 0; p < m->npair; ++p) {
    const std::string name = mj_id2name(m, mjOBJ_PAIR, p) ? mj_id2name(m, mjOBJ_PAIR, p) : "";
    if (name.rfind("arm", 0) == 0 && name.find("_floor") == std::string::npos) {
      EXPECT_EQ(m->pair_friction[5 * p], 0.9) << name;
      EXPECT_EQ(m->pair_friction[5 * p + 1], 0.9) << name;
      ++tip_pairs;
    } else {
      EXPECT_EQ(m->pair_friction[5 * p], plain.model()->pair_friction[5 * p]) << name;
    }
    EXPECT_EQ(m->pair_friction[5 * p + 2], plain.model()->pair_friction[5 * p + 2]) << name;
  }
  EXPECT_EQ(tip_pairs, 8);
}

// The larger object, left on the floor, rests 3 mm further out than the model's: its side is
// where a fingertip meets it.
TEST(WorldVariation, TheWorldSimulatesTheVariedObject) {
  WorldVariation v;
  v.object_radius_delta = 0.003;
  v.object_mass = 0.4;
  SimulatedWorld world(kWorld, v);
  const int object = Id(world.model(), mjOBJ_BODY, "object");
  const double z0 = world.data()->xpos[3 * object + 2];
  for (int i = 0; i < 200; ++i) world.Step();
  EXPECT_NEAR(world.data()->xpos[3 * object + 2], z0, 1e-3);  // stands, does not sink
  EXPECT_EQ(world.model()->body_mass[object], 0.4);
}

TEST(WorldVariation, BadVariationsNameTheElement) {
  WorldVariation mass;
  mass.object_mass = -1;
  try {
    SimulatedWorld world(kWorld, mass);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kWorld);
    EXPECT_THAT(e.element(), HasSubstr("object"));
    EXPECT_THAT(e.problem(), HasSubstr("positive"));
  }
  WorldVariation radius;
  radius.object_radius_delta = -0.04;
  EXPECT_THROW(SimulatedWorld(kWorld, radius), InputError);
  // a model without an object or fingertip pairs
  ModelPtr cartpole = LoadModel(std::string(DEXMPC_SOURCE_DIR) + "/models/cartpole/task.xml");
  const Platform cartpole_platform(cartpole.get(), "cartpole.xml");
  WorldVariation friction;
  friction.fingertip_friction = 1;
  EXPECT_THROW(ApplyWorldVariation(cartpole.get(), cartpole_platform, friction), InputError);
  EXPECT_THROW(ApplyWorldVariation(cartpole.get(), cartpole_platform, mass), InputError);
}

}  // namespace
}  // namespace dexmpc

namespace dexmpc {
namespace {

// The crank's potential energy at the arm's current kinematics: -g . (moment along the shin's x)
double CrankPotential(const mjModel* m, const mjData* d, const ModelArm& arm) {
  const double moment = m->numeric_data[m->numeric_adr[arm.crank_numeric]];
  const mjtNum* r = d->xmat + 9 * arm.shin_body;  // row-major: the shin's x axis is column 0
  return -moment * (m->opt.gravity[0] * r[0] + m->opt.gravity[1] * r[3] + m->opt.gravity[2] * r[6]);
}

TEST(ArmDynamics, CrankGravityIsMinusTheGradientOfItsPotential) {
  SimulatedWorld world(kWorld);
  const mjModel* m = world.model();
  for (int i : {0, 3}) {
    const ModelArm& arm = world.arm(i);
    ASSERT_GE(arm.crank_numeric, 0);
    world.SetArmState(i, {0.3, 0.5, 1.2}, {0, 0, 0});
    DataPtr d = MakeData(m);
    mju_copy(d->qpos, world.data()->qpos, m->nq);
    mj_kinematics(m, d.get());
    const JointArray force = CrankGravity(m, d.get(), arm);
    EXPECT_GT(std::abs(force[2]), 0.01);  // a Phantom's crank: a few hundredths of a N m
    constexpr double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      d->qpos[arm.qpos_adr[j]] += h;
      mj_kinematics(m, d.get());
      const double up = CrankPotential(m, d.get(), arm);
      d->qpos[arm.qpos_adr[j]] -= 2 * h;
      mj_kinematics(m, d.get());
      const double down = CrankPotential(m, d.get(), arm);
      d->qpos[arm.qpos_adr[j]] += h;
      EXPECT_NEAR(force[j], -(up - down) / (2 * h), 1e-8) << j;
    }
  }
}

TEST(ArmDynamics, TheWorldAppliesTheCrankGravityOfEachStepsStart) {
  SimulatedWorld world(kWorld);
  const ModelArm& arm = world.arm(1);
  world.SetArmState(1, {0.1, 0.7, 1.0}, {0.5, -0.3, 0.2});
  const JointArray expected = CrankGravity(world.model(), world.data(), arm);
  world.Step();
  for (int j = 0; j < 3; ++j) EXPECT_EQ(world.data()->qfrc_applied[arm.dof_adr[j]], expected[j]) << j;
}

TEST(ArmDynamics, WrittenDynamicsAreReadBackAndBadOnesNameTheArm) {
  SimulatedWorld world(kWorld);
  ArmDynamicsErrors e;
  e.mass = {0.1, -0.05, 0.02};
  e.frictionloss = {0.3, 0, -0.2};
  e.crank_moment = 0.05;
  const ArmDynamics varied = VaryArmDynamics(world.arm(2).nominal_dynamics, e);
  world.SetArmDynamics(2, varied);
  EXPECT_TRUE(world.arm_dynamics(2) == varied);
  EXPECT_DOUBLE_EQ(world.model()->body_mass[world.arm(2).body[0]], world.arm(2).nominal_dynamics.mass[0] * 1.1);
  ArmDynamics bad = varied;
  bad.frictionloss[1] = -1;
  EXPECT_THAT([&] { world.SetArmDynamics(2, bad); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("arm arm2 dynamics: armature, damping and friction must be >= 0")));
}

}  // namespace
}  // namespace dexmpc
