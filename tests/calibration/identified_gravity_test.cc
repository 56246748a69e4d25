// ApplyIdentifiedGravity (calibration/kinematic_calibration.h): a dynamics calibration's gravity
// written into the planning model as its links' moments, which the held object's mass is read
// against.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/calibration/kinematic_calibration.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/arm_dynamics.h"

namespace dexmpc {
namespace {

const std::string kPlanning = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/planning.xml";

int ParameterIndex(const std::string& name) {
  for (int k = 0; k < kArmDynamicsParameters; ++k) {
    if (ArmDynamicsParameterName(k) == name) return k;
  }
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

// Every arm identified as the model's own parameters, with `change` added to each.
DynamicsCalibration Identified(const mjModel* m, const Platform& platform, const ArmDynamicsParameters& change) {
  DynamicsCalibration c;
  for (const ModelArm& arm : platform.arms()) {
    ArmDynamicsCalibration a;
    a.name = arm.name;
    const ArmDynamicsParameters pi = ArmDynamicsParametersOf(m, arm) + change;
    for (int k = 0; k < kArmDynamicsParameters; ++k) {
      a.parameters.push_back(ArmDynamicsParameterName(k));
      a.definitions.push_back(ArmDynamicsParameterName(k));
      a.value.push_back(pi[k]);
      a.std.push_back(0);
    }
    c.arms.push_back(a);
  }
  return c;
}

// The arm's gravity torques in m at a drawn pose (N m, model joints), and the identified ones.
struct GravityPair {
  JointArray model, identified;
};
GravityPair Gravity(const mjModel* m, const ModelArm& arm, const ArmDynamicsParameters& identified, std::mt19937* rng) {
  const DataPtr d = MakeData(m);
  for (int j = 0; j < kArmJoints; ++j) {
    const int joint = arm.joint[j];
    std::uniform_real_distribution<double> angle(m->jnt_range[2 * joint], m->jnt_range[2 * joint + 1]);
    d->qpos[arm.qpos_adr[j]] = angle(*rng);
  }
  mj_forward(m, d.get());  // qfrc_bias at rest: gravity alone
  GravityPair g;
  const Eigen::Matrix<double, kArmJoints, 1> t =
      ComputeArmDynamicsRegressor(m, d.get(), arm, JointArray{}, JointArray{}) * identified;
  for (int j = 0; j < kArmJoints; ++j) {
    g.model[j] = d->qfrc_bias[arm.dof_adr[j]];
    g.identified[j] = t[j];
  }
  return g;
}

TEST(IdentifiedGravity, TheModelsGravityTorquesBecomeTheIdentifiedOnes) {
  const ModelPtr m = LoadModel(kPlanning);
  const Platform platform(m.get(), kPlanning);
  // links heavier off their axes than the model's, as a real Phantom's are: 2-8 g at 5-10 cm
  ArmDynamicsParameters change = ArmDynamicsParameters::Zero();
  change[ParameterIndex("thigh.mx")] = 0.004;
  change[ParameterIndex("thigh.mz")] = -0.002;
  change[ParameterIndex("shin.mx")] = 0.003;
  change[ParameterIndex("shin.mz")] = 0.001;
  const DynamicsCalibration c = Identified(m.get(), platform, change);
  std::mt19937 rng(3);
  double before = 0;
  for (const ModelArm& arm : platform.arms()) {
    const GravityPair g = Gravity(m.get(), arm, c.arm(arm.name)->Parameters(), &rng);
    for (int j = 1; j < kArmJoints; ++j) before = std::max(before, std::abs(g.identified[j] - g.model[j]));
  }
  ASSERT_GT(before, 5e-3) << "the change must move the torques for the test to mean anything";

  ApplyIdentifiedGravity(c, m.get(), platform, "dynamics.toml");
  for (const ModelArm& arm : platform.arms()) {
    for (int pose = 0; pose < 20; ++pose) {
      const GravityPair g = Gravity(m.get(), arm, c.arm(arm.name)->Parameters(), &rng);
      for (int j = 0; j < kArmJoints; ++j) EXPECT_NEAR(g.model[j], g.identified[j], 1e-9) << arm.name << " joint " << j;
    }
  }
}

// RMS over drawn poses of the difference between m's gravity torques and the identified ones.
double GravityErrorRms(const mjModel* m, const ModelArm& arm, const ArmDynamicsParameters& identified) {
  std::mt19937 rng(7);
  double sum = 0;
  constexpr int kPoses = 300;
  for (int pose = 0; pose < kPoses; ++pose) {
    const GravityPair g = Gravity(m, arm, identified, &rng);
    for (int j = 0; j < kArmJoints; ++j) sum += std::pow(g.model[j] - g.identified[j], 2);
  }
  return std::sqrt(sum / (kPoses * kArmJoints));
}

TEST(IdentifiedGravity, TheCranksGravityIsCarriedByTheShin) {
  const ModelPtr m = LoadModel(kPlanning);
  const Platform platform(m.get(), kPlanning);
  // the parallelogram's crank, which the planning model lacks, turns with the shin's angle: the
  // shin's moments carry its torque
  ArmDynamicsParameters change = ArmDynamicsParameters::Zero();
  change[ParameterIndex("crank.moment")] = 0.003;
  const DynamicsCalibration c = Identified(m.get(), platform, change);
  std::vector<double> before;
  for (const ModelArm& arm : platform.arms()) before.push_back(GravityErrorRms(m.get(), arm, c.arm(arm.name)->Parameters()));
  ApplyIdentifiedGravity(c, m.get(), platform, "dynamics.toml");
  for (size_t i = 0; i < platform.arms().size(); ++i) {
    const ModelArm& arm = platform.arms()[i];
    EXPECT_GT(before[i], 0.01) << arm.name << ": 0.003 kg m makes about 0.017 N m RMS";
    EXPECT_LT(GravityErrorRms(m.get(), arm, c.arm(arm.name)->Parameters()), 1e-9) << arm.name;
  }
}

TEST(IdentifiedGravity, AnArmTheCalibrationLacksIsNamed) {
  const ModelPtr m = LoadModel(kPlanning);
  const Platform platform(m.get(), kPlanning);
  DynamicsCalibration c = Identified(m.get(), platform, ArmDynamicsParameters::Zero());
  c.arms.pop_back();
  try {
    ApplyIdentifiedGravity(c, m.get(), platform, "dynamics.toml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "dynamics.toml");
    EXPECT_NE(e.problem().find(platform.arms().back().name), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dexmpc
