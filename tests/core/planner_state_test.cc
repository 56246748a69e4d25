// PlannerState's mocap bodies over a horizon: a body with a velocity moves along it, a body with
// an angular velocity turns at it from its orientation at the state's time, and a body that does
// not turn keeps the orientation its data already has (a step normalizes it; copying it again
// would move a rollout's bits).
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "../common/temp_path.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/planner_state.h"

namespace dexmpc {
namespace {

constexpr char kTwoTargets[] = R"(
<mujoco>
  <worldbody>
    <body name="a" mocap="true" pos="0 0 1" euler="0 0 20"><geom size="0.01"/></body>
    <body name="b" mocap="true" pos="1 0 0"><geom size="0.01"/></body>
  </worldbody>
</mujoco>)";

TEST(PlannerState, MocapBodiesMoveAndTurnOverTheHorizon) {
  const std::string path = testing::TestTempPath("two_targets", ".xml").string();
  std::ofstream(path) << kTwoTargets;
  const ModelPtr model = LoadModel(path);
  const mjModel* m = model.get();
  const DataPtr data = MakeData(m);
  mjData* d = data.get();
  PlannerState state;
  state.Allocate(m);
  state.time = 2.0;
  state.mocap_vel[0] = 0.5;       // a moves along x at 0.5 m/s
  state.mocap_angvel[2] = -1.5;   // and turns about z at -1.5 rad/s
  const double b_quat[4] = {0.6, 0.8, 0, 0};  // b's orientation in d, not the state's
  mju_copy4(d->mocap_quat + 4, b_quat);
  state.MoveMocapTo(d, 2.4);
  EXPECT_NEAR(d->mocap_pos[0], 0.5 * 0.4, 1e-15);
  const double yaw = 20 * mjPI / 180 - 1.5 * 0.4;
  EXPECT_NEAR(d->mocap_quat[0], std::cos(yaw / 2), 1e-12);
  EXPECT_NEAR(d->mocap_quat[3], std::sin(yaw / 2), 1e-12);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(d->mocap_quat[4 + k], b_quat[k]) << k;  // b does not turn: left as it was
  // ApplyMocapAt copies the orientations first: b's becomes the state's
  state.ApplyMocapAt(d, 2.4);
  EXPECT_EQ(d->mocap_quat[4], 1.0);
  EXPECT_NEAR(d->mocap_quat[3], std::sin(yaw / 2), 1e-12);
}

}  // namespace
}  // namespace dexmpc
