// A plan's setpoints as a driver gets them give the targets the in-process plant takes from the
// Policy itself (RobotPlant::Step), at any time.
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/distributed/arm_setpoints.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/task/task.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

TEST(ArmSetpoints, GiveThePolicysTargetsAtAnyTime) {
  const Task task = LoadTask(kLift);
  const mjModel* m = task.model.get();
  IlqgPlanner planner(task, ReadIlqgSettings(m, task.path), 1);
  PlannerState state;
  state.Allocate(m);
  task.InitialState(state.state.data());
  planner.SetState(state);
  for (int i = 0; i < 5; ++i) planner.Iterate();
  Policy policy;
  planner.AllocatePolicy(&policy);
  planner.GetPolicy(&policy);
  ASSERT_FALSE(policy.empty());
  const FeedforwardSettings feedforward{0.3, 1.0};
  std::vector<double> qpos(m->nq), qvel(m->nv), ctrl(m->nu), contact(m->nv);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> when(policy.start_time() - 0.01, policy.end_time() + 0.01);
  for (const ModelArm& arm : task.platform.arms()) {
    net::PolicySetpoints setpoints;
    ASSERT_TRUE(MakeArmSetpoints(m, policy, arm, feedforward, &setpoints));
    EXPECT_EQ(setpoints.arm, arm.index);
    EXPECT_EQ(setpoints.knots, policy.horizon() + 1);
    for (int trial = 0; trial < 50; ++trial) {
      const double t = when(rng);
      const JointTarget target = SetpointAt(setpoints, t);
      policy.PlannedState(m, t, qpos.data(), qvel.data());
      policy.Action(m, t, nullptr, ctrl.data(), nullptr);
      policy.PlannedContactForce(t, contact.data());
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(target.position[j], qpos[arm.qpos_adr[j]], 1e-12);
        EXPECT_NEAR(target.velocity[j], qvel[arm.dof_adr[j]], 1e-12);
        const double torque = feedforward.feedforward * ctrl[arm.actuator[j]] - contact[arm.dof_adr[j]];
        EXPECT_NEAR(target.torque[j], torque, 1e-9) << arm.name << " joint " << j << " t " << t;
      }
    }
  }
  Policy empty;
  net::PolicySetpoints untouched;
  EXPECT_FALSE(MakeArmSetpoints(m, empty, task.platform.arm(0), feedforward, &untouched));
}

}  // namespace
}  // namespace dexmpc
