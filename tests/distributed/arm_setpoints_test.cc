// A plan made from a Policy gives a servo the targets the Policy itself gives (its own
// evaluation: PlannedState, Action, PlannedContactForce) to the bit, at any time, and its wire
// form (net::PolicySetpoints) carries it unchanged to a driver.
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/distributed/arm_setpoints.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/task/task.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

Policy PlannedPolicy(const Task& task) {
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
  return policy;
}

TEST(ArmSetpoints, GiveThePolicysTargetsAtAnyTime) {
  const Task task = LoadTask(kLift);
  const mjModel* m = task.model.get();
  const Policy policy = PlannedPolicy(task);
  ASSERT_FALSE(policy.empty());
  ArmServoSettings settings;
  settings.feedforward = 0.3;
  settings.contact_feedforward = 0.8;
  std::vector<double> qpos(m->nq), qvel(m->nv), ctrl(m->nu), contact(m->nv);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> when(policy.start_time() - 0.01, policy.end_time() + 0.01);
  ArmPlan plan = MakeArmPlanStorage(kMaxPlanKnots);
  for (const ModelArm& arm : task.platform.arms()) {
    ASSERT_TRUE(MakeArmPlan(m, policy, arm, &plan));
    EXPECT_EQ(plan.knots, policy.horizon() + 1);
    EXPECT_EQ(plan.id, policy.update());
    ArmServo servo(PdSettings{}, settings, kMaxPlanKnots);
    ASSERT_TRUE(servo.SetPlan(plan, 0));
    for (int trial = 0; trial < 50; ++trial) {
      const double t = trial == 0 ? policy.end_time() : when(rng);
      const JointTarget target = servo.PlanTarget(t);
      policy.PlannedState(m, t, qpos.data(), qvel.data());
      policy.Action(m, t, nullptr, ctrl.data(), nullptr);
      policy.PlannedContactForce(t, contact.data());
      for (int j = 0; j < 3; ++j) {
        EXPECT_EQ(target.position[j], qpos[arm.qpos_adr[j]]) << arm.name << " joint " << j << " t " << t;
        EXPECT_EQ(target.velocity[j], qvel[arm.dof_adr[j]]);
        const double torque = settings.feedforward * ctrl[arm.actuator[j]] -
                              settings.contact_feedforward * contact[arm.dof_adr[j]];
        EXPECT_EQ(target.torque[j], torque) << arm.name << " joint " << j << " t " << t;
      }
    }
  }
  Policy empty;
  ArmPlan untouched = MakeArmPlanStorage(kMaxPlanKnots);
  EXPECT_FALSE(MakeArmPlan(m, empty, task.platform.arm(0), &untouched));
  ArmPlan small = MakeArmPlanStorage(policy.horizon());
  EXPECT_FALSE(MakeArmPlan(m, policy, task.platform.arm(0), &small));
}

TEST(ArmSetpoints, TheWireFormCarriesThePlanUnchanged) {
  const Task task = LoadTask(kLift);
  const mjModel* m = task.model.get();
  const Policy policy = PlannedPolicy(task);
  const ModelArm arm = task.platform.arm(2);
  ArmPlan plan = MakeArmPlanStorage(kMaxPlanKnots);
  ASSERT_TRUE(MakeArmPlan(m, policy, arm, &plan));
  net::PolicySetpoints setpoints;
  ASSERT_TRUE(ToSetpoints(plan, arm.index, &setpoints));
  EXPECT_EQ(setpoints.arm, arm.index);
  ArmPlan received = MakeArmPlanStorage(kMaxPlanKnots);
  ASSERT_TRUE(FromSetpoints(setpoints, &received));
  EXPECT_EQ(received.id, plan.id);
  EXPECT_EQ(received.start_time, plan.start_time);
  EXPECT_EQ(received.knot_dt, plan.knot_dt);
  ASSERT_EQ(received.knots, plan.knots);
  for (int k = 0; k < plan.knots; ++k) {
    EXPECT_EQ(received.knot[k].position, plan.knot[k].position) << k;
    EXPECT_EQ(received.knot[k].velocity, plan.knot[k].velocity) << k;
    EXPECT_EQ(received.knot[k].control, plan.knot[k].control) << k;
    EXPECT_EQ(received.knot[k].contact, plan.knot[k].contact) << k;
  }
  ArmPlan small = MakeArmPlanStorage(plan.knots - 1);
  EXPECT_FALSE(FromSetpoints(setpoints, &small));
}

}  // namespace
}  // namespace dexmpc
