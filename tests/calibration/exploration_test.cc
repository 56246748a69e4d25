// The exploration trajectory: from the start to the jig, then a sweep that moves every joint far,
// within its range, keeps every fingertip above the floor and the fingertips apart.
#include <cmath>

#include <gtest/gtest.h>

#include "dexmpc/calibration/exploration.h"
#include "dexmpc/core/model.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

const std::string kPlanning = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/planning.xml";

TEST(Exploration, SweepsEveryJointWithinItsRangeAboveTheFloorWithTheTipsApart) {
  ModelPtr m = LoadModel(kPlanning);
  const std::vector<ArmChain> chains = ReadArmChains(m.get(), kPlanning);
  const int arms = static_cast<int>(chains.size());
  std::vector<ExplorationTrajectory> trajectories;
  const JointArray start = {0.1, 0.6, 2.2};
  for (const ArmChain& chain : chains) trajectories.emplace_back(chain, start);
  const ExplorationTrajectory& first = trajectories.front();
  JointArray q, v;
  first.Target(0, &q, &v);
  EXPECT_EQ(q, start);
  first.Target(ExplorationSettings{}.to_jig + 0.1, &q, &v);
  EXPECT_EQ(q, ToModelJoints(PhantomJigPose()));
  double lowest = INFINITY, closest = INFINITY;
  std::vector<JointArray> low(arms, JointArray{INFINITY, INFINITY, INFINITY}), high(arms, JointArray{-INFINITY, -INFINITY, -INFINITY});
  for (double t = 0; t <= first.duration(); t += 0.01) {
    std::vector<Eigen::Vector3d> tips;
    for (int i = 0; i < arms; ++i) {
      trajectories[i].Target(t, &q, &v);
      for (int j = 0; j < 3; ++j) {
        const int joint = m->dof_jntid[chains[i].arm.dof_adr[j]];
        EXPECT_GE(q[j], m->jnt_range[2 * joint]) << i << " " << j << " t " << t;
        EXPECT_LE(q[j], m->jnt_range[2 * joint + 1]) << i << " " << j << " t " << t;
        EXPECT_LT(std::abs(v[j]), 1.5) << i << " " << j << " t " << t;
        if (t >= first.sweep_start()) low[i][j] = std::min(low[i][j], q[j]), high[i][j] = std::max(high[i][j], q[j]);
      }
      tips.push_back(ShinPointInWorld<double>(chains[i], {}, q.data(), chains[i].tip));
      if (t >= first.sweep_start()) lowest = std::min(lowest, tips.back().z());
    }
    if (t < first.sweep_start()) continue;
    for (int a = 0; a < arms; ++a) {
      for (int b = a + 1; b < arms; ++b) closest = std::min(closest, (tips[a] - tips[b]).norm());
    }
  }
  EXPECT_GT(lowest, 0.03);  // the 12 mm sphere then clears the floor by more than its contacts' 1 cm margin
  EXPECT_GT(closest, 0.05);
  for (int i = 0; i < arms; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_GT(high[i][j] - low[i][j], 0.6) << "arm " << i << " joint " << j;
  }
}

TEST(Exploration, RefusesPartsLongerThanTheRun) {
  ModelPtr m = LoadModel(kPlanning);
  ExplorationSettings s;
  s.duration = 4;
  EXPECT_THROW(ExplorationTrajectory(ReadArmChains(m.get(), kPlanning)[0], {0, 0.4, 2.0}, s), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
