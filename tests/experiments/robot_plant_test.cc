// The robot plant: the world model through the simulated drivers and the PD controller.
#include <gtest/gtest.h>

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/robot_plant.h"
#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

std::vector<RunSample> RunWorld(const Task& task, double duration, int threads = 2) {
  IlqgPlanner planner(task, ReadIlqgSettings(task.model.get(), task.path), threads);
  Agent agent(&planner, AgentSettings{});
  RobotPlant plant(task, task.world_path, ExactlyCalibratedRobot());
  ClosedLoopSettings settings;
  settings.duration = duration;
  ClosedLoop loop(task, &plant, &agent, settings);
  loop.Run(nullptr);
  return loop.samples();
}

TEST(RobotPlant, ObservesTheArmsThroughTheEncoders) {
  const Task task = LoadTask(kLift);
  RobotPlant plant(task, task.world_path, ExactlyCalibratedRobot());
  PlannerState state;
  state.Allocate(task.model.get());
  plant.Observe(&state);
  const mjData* d = plant.simulation()->world_data();
  const double count = 1.3e-4;  // about one encoder count at the joint
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(state.state[i], d->qpos[i], 2 * count) << "joint " << i;
  // quantized: the planner's view is not the world's float
  int differ = 0;
  for (int i = 0; i < 12; ++i) differ += state.state[i] != d->qpos[i];
  EXPECT_GT(differ, 0);
}

TEST(RobotPlant, RunsInLockstepToTheBit) {
  const int threads = 2;
  const std::vector<RunSample> a = RunWorld(LoadTask(kLift), 0.5, threads);
  const std::vector<RunSample> b = RunWorld(LoadTask(kLift), 0.5, threads);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 40u);
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].truth.tips.size(), 4u);
    ASSERT_EQ(a[i].truth.tips, b[i].truth.tips) << i;
  }
  // the plans move the fingertips towards the object
  const std::array<double, 3> tip0 = a.front().truth.tips[0], tip1 = a.back().truth.tips[0];
  EXPECT_LT(std::hypot(tip1[0], tip1[1]), std::hypot(tip0[0], tip0[1]) - 0.01);
}

// A plan that holds the observed state, with the given contact forces on every knot.
Policy HoldingPolicy(const Task& task, const PlannerState& state, const std::vector<double>& contact_force) {
  const mjModel* m = task.model.get();
  const int horizon = 5;
  Policy policy;
  policy.Allocate(m, horizon);
  std::vector<double> states;
  for (int k = 0; k <= horizon; ++k) states.insert(states.end(), state.state.begin(), state.state.end());
  const std::vector<double> controls(horizon * m->nu, 0.0);
  policy.Set(state.time, m->opt.timestep, states.data(), controls.data(), nullptr, 0, 1);
  std::vector<double> forces;
  for (int k = 0; k < horizon; ++k) forces.insert(forces.end(), contact_force.begin(), contact_force.end());
  policy.SetContactForces(forces.data());
  return policy;
}

TEST(RobotPlant, FeedsThePlannedContactTorquesForward) {
  const Task task = LoadTask(kLift);
  const mjModel* m = task.model.get();
  std::vector<double> force(m->nv, 0.0);
  const int shin = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "arm2_shin")];
  const int thigh = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "arm2_thigh")];
  force[shin] = 0.05;   // the object pushes the shin back: the arm must push with -0.05 N m
  force[thigh] = -0.02;
  JointArray torque[2];
  for (int with = 0; with < 2; ++with) {
    RobotPlantSettings settings = ExactlyCalibratedRobot();
    settings.servo.contact_feedforward = with;
    RobotPlant plant(task, task.world_path, settings);
    PlannerState state;
    state.Allocate(m);
    plant.Observe(&state);
    const Policy policy = HoldingPolicy(task, state, force);
    plant.Step(&policy);
    torque[with] = plant.phantom().status(2).torque;
  }
  // the difference is Tᵀ (−f) in the Phantom's joints; nothing else differs between the runs
  const JointArray expected = ToPhantomTorques(JointArray{0.0, 0.02, -0.05});
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(torque[1][j] - torque[0][j], expected[j], 1e-12) << j;
}

TEST(RobotPlant, PlannerSeesTheEstimateNotTheWorld) {
  const Task task = LoadTask(kLift);
  RobotPlant plant(task, task.world_path, ExactlyCalibratedRobot());
  PlannerState state;
  state.Allocate(task.model.get());
  for (int i = 0; i < 200; ++i) plant.Step(nullptr);  // 0.2 s: the mocap has delivered frames
  // move the object in the world: the planner learns of it only through the cameras' delay
  mjData* world = plant.simulation()->mutable_world_data();
  const int object_qpos = plant.simulation()->world_model()->jnt_qposadr[mj_name2id(plant.simulation()->world_model(), mjOBJ_JOINT, "object")];
  plant.Observe(&state);
  const double before = state.state[object_qpos];
  EXPECT_NEAR(before, world->qpos[object_qpos], 0.002);
  EXPECT_NE(before, world->qpos[object_qpos]);  // noisy markers, not the world's number
  world->qpos[object_qpos] += 0.03;
  mj_forward(plant.simulation()->world_model(), world);
  plant.Observe(&state);
  EXPECT_NEAR(state.state[object_qpos], before, 0.002);  // not seen yet
  for (int i = 0; i < 100; ++i) plant.Step(nullptr);
  plant.Observe(&state);
  EXPECT_NEAR(state.state[object_qpos], world->qpos[object_qpos], 0.003);  // seen after the delay
}

}  // namespace
}  // namespace dexmpc
