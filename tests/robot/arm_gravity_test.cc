// The arms' gravity regressor against MuJoCo's own gravity torques (mj_rne at rest): moments
// added to a model's links change its gravity torques by exactly Y(q) times the moments, at random
// joint angles, on the planning model (counterbalanced: zero) and the world's (not).
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/arm_gravity.h"

namespace dexmpc {
namespace {

const std::string kModels = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/";

// The gravity torques at rest of m at d's positions.
std::vector<double> GravityTorques(const mjModel* m, mjData* d) {
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  std::vector<double> torques(m->nv);
  mj_rne(m, d, 0, torques.data());
  return torques;
}

void ExpectRegressorMatchesMuJoCo(const std::string& file) {
  ModelPtr model = LoadModel(kModels + file);
  ModelPtr moved = CopyModel(model.get());
  const Platform platform(model.get(), file);
  const std::vector<ModelArm>& arms = platform.arms();
  const ArmGravityMoments moments = {1.3e-3, -0.4e-3, 0.5e-3, 0.2e-3};
  for (const ModelArm& arm : arms) AddArmGravityMoments(moved.get(), arm, moments, file);
  DataPtr d = MakeData(model.get()), dm = MakeData(moved.get());
  std::mt19937 rng(7);
  std::vector<double> jacobian(3 * model->nv);
  for (int trial = 0; trial < 20; ++trial) {
    for (const ModelArm& arm : arms) {
      for (int j = 0; j < kArmJoints; ++j) {
        const int joint = arm.joint[j];
        std::uniform_real_distribution<double> angle(model->jnt_range[2 * joint], model->jnt_range[2 * joint + 1]);
        d->qpos[arm.qpos_adr[j]] = dm->qpos[arm.qpos_adr[j]] = angle(rng);
      }
    }
    const std::vector<double> before = GravityTorques(model.get(), d.get());
    const std::vector<double> after = GravityTorques(moved.get(), dm.get());
    for (const ModelArm& arm : arms) {
      ArmGravityRegressor y;
      ComputeArmGravityRegressor(model.get(), d.get(), arm, jacobian.data(), &y);
      const Eigen::Vector3d predicted = y * Eigen::Vector4d(moments.data());
      for (int j = 0; j < kArmJoints; ++j) {
        EXPECT_NEAR(after[arm.dof_adr[j]] - before[arm.dof_adr[j]], predicted[j], 1e-12)
            << file << " " << arm.name << " joint " << j << " trial " << trial;
      }
      // a moment makes a torque: none of Y's columns is zero everywhere
      EXPECT_GT(y.norm(), 1e-3);
    }
  }
}

TEST(ArmGravity, RegressorIsMuJoCosGravityOnThePlanningModel) { ExpectRegressorMatchesMuJoCo("planning.xml"); }

TEST(ArmGravity, RegressorIsMuJoCosGravityOnTheWorldModel) { ExpectRegressorMatchesMuJoCo("world.xml"); }

TEST(ArmGravity, AMasslessLinkCannotCarryMoments) {
  ModelPtr model = LoadModel(kModels + "planning.xml");
  const ModelArm arm = Platform(model.get(), "planning.xml").arm(0);
  model->body_mass[model->dof_bodyid[arm.dof_adr[2]]] = 0;
  try {
    AddArmGravityMoments(model.get(), arm, {0, 0, 1e-3, 0}, "cal.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("arm0_shin"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dexmpc
