// The exploration trajectory: from the start to the jig, then a sweep that moves every joint far,
// within its range, keeps every fingertip above the floor and the fingertips apart, then still
// poses.
#include <cmath>

#include <gtest/gtest.h>

#include "dexmpc/calibration/exploration.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

const std::string kPlanning = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/planning.xml";

TEST(Exploration, SweepsEveryJointWithinItsRangeAboveTheFloorWithTheTipsApart) {
  ModelPtr m = LoadModel(kPlanning);
  const std::vector<ArmChain> chains = ReadArmChains(m.get(), Platform(m.get(), kPlanning));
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

// After the sweep the arm is held still at poses spread over the sweep's path (the arms' gravity
// is fitted there): in each window the target stands, and the poses differ.
TEST(Exploration, HoldsStillPosesAfterTheSweep) {
  ModelPtr m = LoadModel(kPlanning);
  const ExplorationTrajectory trajectory(ReadArmChains(m.get(), Platform(m.get(), kPlanning))[0], {0.1, 0.6, 2.2});
  const ExplorationSettings s;
  const std::vector<std::array<double, 2>> windows = trajectory.StillWindows();
  ASSERT_EQ(static_cast<int>(windows.size()), s.still_poses);
  EXPECT_DOUBLE_EQ(trajectory.duration(), s.duration + s.still_poses * (s.still_move + s.still_hold));
  std::vector<JointArray> poses;
  for (const std::array<double, 2>& w : windows) {
    EXPECT_GE(w[0], trajectory.sweep_end());
    EXPECT_LE(w[1], trajectory.duration() + 1e-9);
    JointArray first, q, v;
    trajectory.Target(w[0], &first, &v);
    for (double t = w[0]; t < w[1] - 1e-3; t += 0.01) {
      trajectory.Target(t, &q, &v);
      for (int j = 0; j < kArmJoints; ++j) {
        EXPECT_EQ(q[j], first[j]) << "at " << t;
        EXPECT_EQ(v[j], 0.0) << "at " << t;
      }
    }
    for (const JointArray& other : poses) {
      double distance = 0;
      for (int j = 0; j < kArmJoints; ++j) distance += std::abs(first[j] - other[j]);
      EXPECT_GT(distance, 0.2);
    }
    poses.push_back(first);
  }
}

TEST(Exploration, RefusesPartsLongerThanTheRun) {
  ModelPtr m = LoadModel(kPlanning);
  ExplorationSettings s;
  s.duration = 4;
  const ArmChain chain = ReadArmChains(m.get(), Platform(m.get(), kPlanning))[0];
  EXPECT_THROW(ExplorationTrajectory(chain, {0, 0.4, 2.0}, s), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
