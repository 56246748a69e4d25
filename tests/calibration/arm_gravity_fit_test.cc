// The arms' gravity fit on synthetic still poses: torques made from known moments through the
// planning model's gravity are fitted back; poses near a joint's range end are left out, and an
// arm with too few poses left gets no fit.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/calibration/arm_gravity_fit.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

const std::string kPlanning = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/planning.xml";

// A log of one arm held at `poses` (model joints), 100 samples each, with the torques that hold
// moments `truth` (plus `lean` at the thigh where a pose is near the thigh's upper end).
ExplorationLog StillLog(const mjModel* m, const ModelArm& arm, const ArmCalibration& decoding,
                        const std::vector<JointArray>& poses, const ArmGravityMoments& truth, double lean) {
  ModelPtr held = CopyModel(m);
  AddArmGravityMoments(held.get(), arm, truth, "truth");
  DataPtr d = MakeData(held.get());
  std::vector<double> torques(m->nv);
  ExplorationLog log;
  log.encoders.resize(1);
  log.torques.resize(1);
  double t = 0;
  const int thigh_joint = arm.joint[1];
  for (const JointArray& q : poses) {
    log.still.push_back({t, t + 0.099});
    for (int j = 0; j < kArmJoints; ++j) d->qpos[arm.qpos_adr[j]] = q[j];
    mj_kinematics(held.get(), d.get());
    mj_comPos(held.get(), d.get());
    mj_comVel(held.get(), d.get());
    mj_rne(held.get(), d.get(), 0, torques.data());
    JointArray tau;
    for (int j = 0; j < kArmJoints; ++j) tau[j] = torques[arm.dof_adr[j]];
    if (q[1] > m->jnt_range[2 * thigh_joint + 1] - 0.2) tau[1] += lean;
    for (int k = 0; k < 100; ++k, t += 0.001) {
      log.encoders[0].push_back(EncoderSample{t, AnglesToCounts(ToPhantomJoints(q), decoding)});
      log.torques[0].push_back(ToPhantomTorques(tau));
    }
  }
  return log;
}

class ArmGravityFitTest : public ::testing::Test {
 protected:
  ModelPtr m_ = LoadModel(kPlanning);
  ModelArm arm_ = Platform(m_.get(), kPlanning).arm(0);
  ArmCalibration decoding_ = NominalCalibrations({arm_}).front();
  ArmGravityMoments truth_ = {1.05e-3, -2e-4, 3.5e-4, 1e-4};
};

TEST_F(ArmGravityFitTest, FitsTheMomentsBackAndLeavesOutAPoseOnItsStop) {
  const std::vector<JointArray> poses = {{0.3, 0.3, 1.8}, {-0.4, 0.9, 2.0}, {0.1, 0.6, 1.6}, {0.0, 1.2, 2.4}, {0.2, 1.7, 2.3}};
  const ExplorationLog log = StillLog(m_.get(), arm_, decoding_, poses, truth_, 0.1);
  const std::vector<ArmGravityFit> fits = FitArmGravity(m_.get(), {arm_}, log, {decoding_});
  ASSERT_EQ(fits.size(), 1u);
  EXPECT_EQ(fits[0].poses, 4);  // the thigh at 1.7 rad, 0.05 from its end, leans on its stop
  // to the encoders' quantization (1.2e-4 rad a count)
  for (int k = 0; k < kArmGravityMoments; ++k) EXPECT_NEAR(fits[0].moments[k], truth_[k], 2e-6) << k;
  EXPECT_LT(fits[0].residual_rms, 1e-5);
}

TEST_F(ArmGravityFitTest, TooFewPosesGiveNoFit) {
  const ExplorationLog log = StillLog(m_.get(), arm_, decoding_, {{0.3, 0.3, 1.8}, {-0.4, 0.9, 2.0}}, truth_, 0);
  const std::vector<ArmGravityFit> fits = FitArmGravity(m_.get(), {arm_}, log, {decoding_});
  EXPECT_EQ(fits[0].poses, 2);
  EXPECT_EQ(fits[0].moments, ArmGravityMoments{});
}

TEST_F(ArmGravityFitTest, ALogWithoutTorquesIsAnError) {
  ExplorationLog log = StillLog(m_.get(), arm_, decoding_, {{0.3, 0.3, 1.8}}, truth_, 0);
  log.torques.clear();
  EXPECT_THROW(FitArmGravity(m_.get(), {arm_}, log, {decoding_}), InputError);
}

}  // namespace
}  // namespace dexmpc
