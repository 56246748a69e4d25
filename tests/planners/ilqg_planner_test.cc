// iLQG on the tasks: steady descent under a large regularization, convergence on the cart-pole,
// control limits.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dexmpc/core/object_radius.h"
#include "dexmpc/core/sphere_cylinder_collision.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/planners/state_recording.h"

namespace dexmpc {
namespace {

const std::string kModels = std::string(DEXMPC_SOURCE_DIR) + "/models/";

PlannerState InitialState(const Task& task) {
  PlannerState state;
  state.Allocate(task.model.get());
  task.InitialState(state.state.data());
  return state;
}

// Two one-thread planners on a task whose settings differ, both at the task's initial state.
struct PlannerPair {
  PlannerPair(const Task& task, const IlqgSettings& first_settings, const IlqgSettings& second_settings)
      : first(task, first_settings, 1), second(task, second_settings, 1) {
    first.SetState(InitialState(task));
    second.SetState(InitialState(task));
  }
  IlqgPlanner first, second;
};

// Under a large regularization (mu near 10) each step is short: the line search accepts the
// full step every iteration, and the cost still falls steadily (0.960 of the warm start's after
// 8 iterations when measured; the bound 0.98 fails if the steps stop making progress).
TEST(IlqgPlanner, UnderHighRegularizationEveryIterationTakesTheFullStepAndLowersTheCost) {
  const Task task = LoadTask(kModels + "phantom_lift/task.xml");
  IlqgSettings settings = ReadIlqgSettings(task.model.get(), task.path);
  settings.regularization_init = 10;
  settings.regularization_factor = 1.0001;  // mu stays near 10
  IlqgPlanner planner(task, settings, 2);
  planner.SetState(InitialState(task));
  double initial = 0, cost = 0;
  for (int i = 0; i < 8; ++i) {
    const IterationReport r = planner.Iterate();
    if (i == 0) initial = r.warm_start_cost;
    EXPECT_GT(r.regularization, 9.0);
    EXPECT_TRUE(r.improved) << "iteration " << i;
    EXPECT_EQ(r.alpha, 1.0) << "iteration " << i;
    cost = r.cost;
  }
  EXPECT_LT(cost, 0.98 * initial);
}

// The batched line search rolls out the step sizes two at a time, largest first, and stops at
// the first batch with an accepted step. Whenever the all-at-once search (batch 0) picks a step
// of the first batch, the batched one must pick the same, to the bit, from two rollouts.
TEST(IlqgPlanner, BatchedLineSearchPicksTheFullSearchsStepFromItsFirstBatch) {
  const Task task = LoadTask(kModels + "phantom_lift/task.xml");
  IlqgSettings all = ReadIlqgSettings(task.model.get(), task.path);
  all.line_search_batch = 0;
  IlqgSettings batched = all;
  batched.line_search_batch = 2;
  PlannerPair pair(task, all, batched);
  IlqgPlanner& full = pair.first;
  IlqgPlanner& fast = pair.second;
  const double second_alpha = std::pow(10.0, all.line_search_min_exponent / (all.line_search_steps - 1));
  int compared = 0;
  for (int i = 0; i < 30; ++i) {
    const IterationReport a = full.Iterate();
    const IterationReport b = fast.Iterate();
    if (!a.improved) break;
    EXPECT_EQ(a.line_search_rollouts, all.line_search_steps) << "iteration " << i;
    if (a.alpha != 1.0 && a.alpha != second_alpha) break;  // from here the two plans differ
    EXPECT_EQ(b.alpha, a.alpha) << "iteration " << i;
    EXPECT_EQ(b.cost, a.cost) << "iteration " << i;
    EXPECT_EQ(b.line_search_rollouts, 2) << "iteration " << i;
    ++compared;
  }
  EXPECT_GE(compared, 3);
}

TEST(IlqgPlanner, SwingsTheCartPoleUpFromRest) {
  const Task task = LoadTask(kModels + "cartpole/task.xml");
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 2);
  const PlannerState start = InitialState(task);
  planner.SetState(start);
  const double initial = planner.Iterate().cost;
  for (int i = 0; i < 60; ++i) planner.Iterate();
  const Trajectory& plan = planner.nominal();
  EXPECT_LT(plan.total_cost, 0.8 * initial);
  // the pole ends upright (hinge angle 0 mod 2 pi) and nearly still
  const double hinge = plan.state(plan.horizon)[1];
  EXPECT_LT(std::abs(std::remainder(hinge, 2 * std::numbers::pi)), 0.15);
  EXPECT_LT(std::abs(plan.state(plan.horizon)[3]), 1.0);
  // the controls respect the actuator's range, and use it
  double peak = 0;
  for (int t = 0; t < plan.horizon; ++t) {
    EXPECT_LE(std::abs(plan.control(t)[0]), 30.0 + 1e-12);
    peak = std::max(peak, std::abs(plan.control(t)[0]));
  }
  EXPECT_GT(peak, 29.0);
}

TEST(IlqgPlanner, RespectsControlLimitsOnTheLift) {
  const Task task = LoadTask(kModels + "phantom_lift/task.xml");
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 2);
  planner.SetState(InitialState(task));
  for (int i = 0; i < 5; ++i) planner.Iterate();
  const mjModel* m = task.model.get();
  const Trajectory& plan = planner.nominal();
  for (int t = 0; t < plan.horizon; ++t) {
    for (int i = 0; i < m->nu; ++i) {
      EXPECT_GE(plan.control(t)[i], m->actuator_ctrlrange[2 * i] - 1e-12);
      EXPECT_LE(plan.control(t)[i], m->actuator_ctrlrange[2 * i + 1] + 1e-12);
    }
  }
}

TEST(IlqgPlanner, DerivativeSkipInterpolatesBetweenEvaluatedKnots) {
  const Task task = LoadTask(kModels + "phantom_lift/task.xml");
  IlqgSettings every = ReadIlqgSettings(task.model.get(), task.path);
  every.derivative_skip = 1;
  IlqgSettings skipping = every;
  skipping.derivative_skip = 4;
  PlannerPair pair(task, every, skipping);
  IlqgPlanner& full = pair.first;
  IlqgPlanner& sparse = pair.second;
  full.Iterate();
  sparse.Iterate();
  const auto& a = full.derivatives();
  const auto& b = sparse.derivatives();
  const int n = every.horizon;
  // evaluated knots (0, 4, ..., 24, the last running knot 29 and the final one) agree exactly
  for (int t : {0, 4, 8, 24, n - 1, n}) {
    EXPECT_EQ((a[t].cx - b[t].cx).norm(), 0.0) << t;
    if (t < n) {
      EXPECT_EQ((a[t].A - b[t].A).norm(), 0.0) << t;
    }
  }
  // knot 2 lies halfway between knots 0 and 4; 28, next to the last running knot, is not
  // evaluated but lies 4/5 of the way from 24 to 29
  EXPECT_NEAR((b[2].A - 0.5 * (b[0].A + b[4].A)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b[28].A - (0.2 * b[24].A + 0.8 * b[29].A)).norm(), 0.0, 1e-12);
  EXPECT_GT((a[28].A - b[28].A).norm(), 0.0);
  EXPECT_NEAR((b[3].B - (0.25 * b[0].B + 0.75 * b[4].B)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b[2].cxx - 0.5 * (b[0].cxx + b[4].cxx)).norm(), 0.0, 1e-12);
}

// An identified radius change (SetObjectParameters) reaches every worker's model:
// the planner plans, to the bit, as one built on a model whose object has that radius; NaN keeps
// the change in force, and one that would leave a geom under 1 mm is not taken.
TEST(IlqgPlanner, PlansWithTheIdentifiedRadiusChange) {
  const std::string path = kModels + "phantom_lift/task.xml";
  const Task task = LoadTask(path);
  Task grown = LoadTask(path);
  const ObjectRadius radius(grown.model.get(), grown.platform.RequireObject("the test").body, path);
  radius.Apply(grown.model.get(), 0.0025);
  const IlqgSettings settings = ReadIlqgSettings(task.model.get(), task.path);
  IlqgPlanner told(task, settings, 2), built(grown, settings, 2);
  EXPECT_EQ(told.object_radius_change(), 0);
  // the object 1 mm from arm 0's fingertip: the grown object touches it
  PlannerState state = InitialState(task);
  {
    const DataPtr d = MakeData(task.model.get());
    mju_copy(d->qpos, state.state.data(), task.model->nq);
    mj_kinematics(task.model.get(), d.get());
    const double* tip = d->site_xpos + 3 * mj_name2id(task.model.get(), mjOBJ_SITE, "arm0_tip");
    const double out = std::hypot(tip[0], tip[1]), gap = 0.035 + 0.012 + 0.001;
    const int object = task.model->jnt_qposadr[mj_name2id(task.model.get(), mjOBJ_JOINT, "object")];
    state.state[object] = tip[0] * (1 - gap / out);
    state.state[object + 1] = tip[1] * (1 - gap / out);
    state.state[object + 2] = std::max(0.06, tip[2] - 0.02);
  }
  const PlannerState moved = state;
  built.SetState(moved);
  told.SetState(state);
  told.SetObjectParameters({.radius_change = 0.0025});
  EXPECT_EQ(told.object_radius_change(), 0.0025);
  EXPECT_EQ(told.model()->geom_size[3 * radius.main_cylinder()], 0.035 + 0.0025);
  told.SetObjectParameters({.radius_change = NAN});
  told.SetObjectParameters({.radius_change = -0.05});  // the lip and the body under 1 mm
  EXPECT_EQ(told.object_radius_change(), 0.0025);
  // and the change matters: the model's own object plans otherwise
  IlqgPlanner plain(task, settings, 2);
  plain.SetState(moved);
  for (int i = 0; i < 4; ++i) {
    const IterationReport a = told.Iterate(), b = built.Iterate(), c = plain.Iterate();
    ASSERT_EQ(a.cost, b.cost) << "iteration " << i;
    EXPECT_NE(a.cost, c.cost) << "iteration " << i;
  }
}

TEST(IlqgPlanner, NonFiniteStateGivesNoPlanAndNoCrash) {
  const Task task = LoadTask(kModels + "phantom_lift/task.xml");
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), 1);
  PlannerState state = InitialState(task);
  state.state[3] = NAN;
  planner.SetState(state);
  const IterationReport r = planner.Iterate();
  EXPECT_FALSE(r.improved);
  Policy policy;
  planner.AllocatePolicy(&policy);
  planner.GetPolicy(&policy);
  EXPECT_TRUE(policy.empty());
}

// planner:analytic_sphere_cylinder reaches every worker's model: on two threads, from a held grasp
// of the recorded lift, a planner on a task loaded with MuJoCo's collider plans to the bit as one
// on the task loaded with the closed form (every model of it analytic), and not as one with MPR;
// the task's own model keeps its collider.
TEST(IlqgPlanner, AnalyticSphereCylinderSettingPlansWithTheClosedForm) {
  const std::string path = kModels + "phantom_lift/task.xml";
  const Task engine = LoadTask(path, SphereCylinderCollider::kMuJoCo);
  const Task analytic_task = LoadTask(path);
  ASSERT_EQ(SphereCylinderColliderOf(engine.model.get()), SphereCylinderCollider::kMuJoCo);
  ASSERT_EQ(SphereCylinderColliderOf(analytic_task.model.get()), SphereCylinderCollider::kAnalytic);
  const std::vector<PlannerState> lift =
      ReadPlannerStates(engine.model.get(), std::string(DEXMPC_SOURCE_DIR) + "/bench/reference/lift_states.csv");
  ASSERT_GT(lift.size(), 100u);
  const PlannerState& grasp = lift[100];  // 2 s: held
  const IlqgSettings settings = ReadIlqgSettings(engine.model.get(), engine.path);
  ASSERT_FALSE(settings.analytic_sphere_cylinder);
  IlqgSettings analytic = settings;
  analytic.analytic_sphere_cylinder = true;
  const auto plan = [&](const Task& task, const IlqgSettings& s, SphereCylinderCollider expected) {
    IlqgPlanner planner(task, s, 2);
    EXPECT_EQ(SphereCylinderColliderOf(planner.model()), expected);
    planner.SetState(grasp);
    for (int i = 0; i < 3; ++i) planner.Iterate();
    return planner.nominal().controls;
  };
  const std::vector<double> mpr = plan(engine, settings, SphereCylinderCollider::kMuJoCo);
  const std::vector<double> registered = plan(engine, analytic, SphereCylinderCollider::kAnalytic);
  EXPECT_EQ(SphereCylinderColliderOf(engine.model.get()), SphereCylinderCollider::kMuJoCo);
  EXPECT_EQ(registered, plan(analytic_task, settings, SphereCylinderCollider::kAnalytic));
  EXPECT_NE(registered, mpr);
  // the planner unregistered its models when it went: a plain one plans with MPR again, also
  // where its models reuse the freed ones' addresses
  EXPECT_EQ(plan(engine, settings, SphereCylinderCollider::kMuJoCo), mpr);
}

}  // namespace
}  // namespace dexmpc
