// The templated forward kinematics of calibration against MuJoCo's.
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/calibration/kinematic_calibration.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

const std::string kPlanning = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/planning.xml";

// A calibration with random parameters of the size calibration finds.
KinematicCalibration RandomCalibration(const mjModel* m, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  KinematicCalibration c;
  for (const ArmChain& chain : ReadArmChains(m, Platform(m, kPlanning))) {
    ArmKinematicCalibration a;
    a.name = chain.arm.name;
    a.jig = PhantomJigPose();
    for (int j = 0; j < 3; ++j) {
      a.encoder_offset[j] = 0.035 * u(*rng);
      a.ratio_scale[j] = 1 + 0.02 * u(*rng);
    }
    a.tip_marker = chain.tip_marker + 0.003 * Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
    a.fingertip = chain.tip + 0.003 * Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
    a.base_offset = 0.003 * Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
    a.base_tilt = 0.03 * Eigen::Vector2d(u(*rng), u(*rng));
    c.arms.push_back(a);
  }
  return c;
}

// Both sites of every arm by ShinPointInWorld and by mj_kinematics, at random joints; with a
// calibration, the model carries it and the templated kinematics take its parameters.
void ExpectKinematicsAgree(const KinematicCalibration* calibration) {
  ModelPtr m = LoadModel(kPlanning);
  const Platform platform(m.get(), kPlanning);
  const std::vector<ArmChain> nominal = ReadArmChains(m.get(), platform);
  if (calibration) ApplyToModel(*calibration, m.get(), platform, "test");
  DataPtr d = MakeData(m.get());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 100; ++trial) {
    for (const ArmChain& chain : nominal) {
      for (int j = 0; j < 3; ++j) {
        const int joint = chain.arm.joint[j];
        const double low = m->jnt_range[2 * joint], high = m->jnt_range[2 * joint + 1];
        d->qpos[m->jnt_qposadr[joint]] = low + (high - low) * u(rng);
      }
    }
    mj_kinematics(m.get(), d.get());
    for (size_t i = 0; i < nominal.size(); ++i) {
      const ArmChain& chain = nominal[i];
      double theta[3];
      for (int j = 0; j < 3; ++j) theta[j] = d->qpos[chain.arm.qpos_adr[j]];
      BaseCorrection<double> base;
      Eigen::Vector3d marker = chain.tip_marker, tip = chain.tip;
      if (calibration) {
        const ArmKinematicCalibration& a = calibration->arms[i];
        base.offset = a.base_offset;
        base.tilt_x = a.base_tilt.x();
        base.tilt_y = a.base_tilt.y();
        marker = a.tip_marker;
        tip = a.fingertip;
      }
      const int marker_site = chain.arm.tip_marker, tip_site = chain.arm.tip_site;
      const Eigen::Vector3d mujoco_marker = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * marker_site);
      const Eigen::Vector3d mujoco_tip = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * tip_site);
      EXPECT_LT((ShinPointInWorld<double>(chain, base, theta, marker) - mujoco_marker).norm(), 1e-9) << chain.arm.name;
      EXPECT_LT((ShinPointInWorld<double>(chain, base, theta, tip) - mujoco_tip).norm(), 1e-9) << chain.arm.name;
    }
  }
}

TEST(ArmChain, TemplatedKinematicsEqualMuJoCos) { ExpectKinematicsAgree(nullptr); }

TEST(ArmChain, TemplatedKinematicsEqualMuJoCosWithACalibrationApplied) {
  ModelPtr m = LoadModel(kPlanning);
  std::mt19937 rng(7);
  const KinematicCalibration c = RandomCalibration(m.get(), &rng);
  ExpectKinematicsAgree(&c);
}

TEST(ArmChain, NeedsTheTipMarkerAndATurntableOnTheBase) {
  ModelPtr m = LoadModel(kPlanning);
  const Platform platform(m.get(), kPlanning);
  ModelArm no_marker = platform.arm(1), loose = platform.arm(2);
  no_marker.tip_marker = -1;
  loose.turntable_on_base = false;
  for (const auto& [arm, element] : {std::pair{no_marker, "arm1_tip_marker"}, std::pair{loose, "arm2_turntable"}}) {
    try {
      ReadArmChain(m.get(), arm, kPlanning);
      ADD_FAILURE() << element;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(element), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace dexmpc
