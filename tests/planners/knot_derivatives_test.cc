// mjd_transitionFD's output layout in MuJoCo 2.2.2, the knot derivatives built on it, and the
// final knot's cheaper path.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/core/state.h"
#include "dexmpc/planners/ilqg/knot_derivatives.h"
#include "dexmpc/planners/state_recording.h"
#include "dexmpc/task/task.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

// One slide joint driven by a motor; sensors: the joint position (depends on the state only)
// and the actuator force (depends on the control only; in actuator units: the gear acts on the
// joint, not on the force).
std::string WriteModel() {
  const auto path = testing::TestTempPath("knot_derivatives", ".xml");
  std::ofstream(path) << R"(<mujoco><option timestep="0.01"/>
  <worldbody><body><joint name="j" type="slide" damping="0.5"/><geom size="0.1" mass="2"/></body></worldbody>
  <actuator><motor name="m" joint="j" gear="3"/></actuator>
  <sensor><jointpos name="pos" joint="j"/><actuatorfrc name="force" actuator="m"/></sensor>
  <custom><text name="cost:pos" data="sensor=pos; norm=quadratic; weight=2"/>
          <text name="cost:force" data="sensor=force; norm=quadratic; weight=0.5"/></custom>
</mujoco>)";
  return path.string();
}

TEST(KnotDerivatives, TransitionFdLayoutAndTimeRestored) {
  const Task task = LoadTask(WriteModel());
  const mjModel* m = task.model.get();
  DataPtr d = MakeData(m);
  KnotWorkspace work;
  work.Allocate(m);
  KnotDerivatives out;
  out.Allocate(TangentDim(m), m->nu);
  const double state[2] = {0.3, -0.2};  // qpos, qvel
  const double ctrl[1] = {0.7};
  const double warmstart[1] = {0};
  // residuals at the state: pos = 0.3, force = ctrl = 0.7
  const double residuals[2] = {0.3, 0.7};
  ComputeKnotDerivatives(m, d.get(), task.cost, 1.25, state, ctrl, warmstart, residuals, false, 1e-6,
                         false, &work, &out);
  EXPECT_EQ(d->time, 1.25);
  // C is nsensordata x (2nv + na): row 0 (pos) = [1, 0]; row 1 (force) = [0, 0]
  ASSERT_EQ(work.C.size(), 2u * 2u);
  EXPECT_NEAR(work.C[0], 1.0, 1e-6);
  EXPECT_NEAR(work.C[1], 0.0, 1e-6);
  EXPECT_NEAR(work.C[2], 0.0, 1e-6);
  EXPECT_NEAR(work.C[3], 0.0, 1e-6);
  // D is nsensordata x nu: d pos / du = 0, d force / du = 1
  ASSERT_EQ(work.D.size(), 2u);
  EXPECT_NEAR(work.D[0], 0.0, 1e-6);
  EXPECT_NEAR(work.D[1], 1.0, 1e-6);
  // the cost's derivatives from them: c = 2 pos^2 + 0.5 force^2
  EXPECT_NEAR(out.cx[0], 2 * 2 * 0.3, 1e-5);
  EXPECT_NEAR(out.cu[0], 0.5 * 2 * 0.7, 1e-5);
  EXPECT_NEAR(out.cuu(0, 0), 0.5 * 2, 1e-4);
  EXPECT_NEAR(out.cxx(0, 0), 4.0, 1e-4);
  // B: a unit of control changes the velocity after one step by dt * gear / (mass + dt * damping)
  EXPECT_NEAR(out.B(1, 0), 0.01 * 3 / (2 + 0.01 * 0.5), 1e-6);
  EXPECT_NEAR(out.A(0, 0), 1.0, 1e-6);
}

// The final knot's cost derivatives from position nudges of the kinematics (the lift task's
// sensors are all position-stage) equal those of a full mjd_transitionFD, on real grasps of the
// recorded lift, with forward and centred differences.
TEST(KnotDerivatives, FinalKnotFromPositionSensorsEqualsTransitionFd) {
  const std::string source = DEXMPC_SOURCE_DIR;
  const Task task = LoadTask(source + "/models/phantom_lift/task.xml");
  const mjModel* m = task.model.get();
  const std::vector<PlannerState> lift = ReadPlannerStates(m, source + "/bench/reference/lift_states.csv");
  DataPtr d = MakeData(m);
  KnotWorkspace fast, full;
  fast.Allocate(m);
  full.Allocate(m);
  ASSERT_TRUE(fast.position_sensors_only);
  full.position_sensors_only = false;
  const int nx = TangentDim(m);
  std::vector<double> residuals(task.cost.residual_dim());
  for (size_t i = 0; i < lift.size(); i += 60) {
    SetState(m, d.get(), lift[i].state.data());
    lift[i].ApplyMocap(d.get());
    mj_forward(m, d.get());
    task.cost.Residuals(d->sensordata, d->ctrl, residuals.data());
    const std::vector<double> warmstart(d->qacc, d->qacc + m->nv);
    for (bool centered : {false, true}) {
      KnotDerivatives a, b;
      a.Allocate(nx, m->nu);
      b.Allocate(nx, m->nu);
      ComputeKnotDerivatives(m, d.get(), task.cost, lift[i].time, lift[i].state.data(), nullptr, warmstart.data(),
                             residuals.data(), true, 1e-6, centered, &fast, &a);
      ComputeKnotDerivatives(m, d.get(), task.cost, lift[i].time, lift[i].state.data(), nullptr, warmstart.data(),
                             residuals.data(), true, 1e-6, centered, &full, &b);
      EXPECT_LT((a.cx - b.cx).norm(), 1e-9 * (1 + b.cx.norm())) << "t = " << lift[i].time << " centred " << centered;
      EXPECT_LT((a.cxx - b.cxx).norm(), 1e-9 * (1 + b.cxx.norm())) << "t = " << lift[i].time << " centred " << centered;
      EXPECT_GT(b.cxx.norm(), 0);
    }
  }
}

// A model with a sensor beyond the position stage keeps the full mjd_transitionFD at the final knot.
TEST(KnotDerivatives, VelocitySensorsKeepTheFullPath) {
  const Task task = LoadTask(WriteModel());  // jointpos and actuatorfrc (an acceleration-stage sensor)
  KnotWorkspace work;
  work.Allocate(task.model.get());
  EXPECT_FALSE(work.position_sensors_only);
}

}  // namespace
}  // namespace dexmpc
