// Plans carry their contacts' generalized forces from the rollout to the controller.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/core/model.h"
#include "dexmpc/core/state.h"
#include "dexmpc/planners/ilqg/rollout.h"
#include "dexmpc/planners/policy.h"
#include "dexmpc/task/cost.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

// A 0.5 kg box resting on the floor.
ModelPtr LoadBoxOnTheFloor() {
  const auto path = testing::TestTempPath("policy_contact_force", ".xml");
  std::ofstream(path) << R"(<mujoco><option timestep="0.002"/><worldbody>
    <geom type="plane" size="1 1 0.1"/>
    <body pos="0 0 0.05"><freejoint/><geom type="box" size="0.05 0.05 0.05" mass="0.5"/></body>
    </worldbody></mujoco>)";
  return LoadModel(path.string());
}

TEST(PolicyContactForce, RolloutsRecordTheContactsAtEveryKnot) {
  const ModelPtr m = LoadBoxOnTheFloor();
  const DataPtr d = MakeData(m.get());
  for (int i = 0; i < 500; ++i) mj_step(m.get(), d.get());  // 1 s: at rest
  std::vector<double> x0(StateDim(m.get()));
  GetState(m.get(), d.get(), x0.data());
  const std::vector<double> warmstart(d->qacc_warmstart, d->qacc_warmstart + m->nv);
  const Cost cost;  // no terms: the rollout only steps
  Trajectory trajectory;
  trajectory.Allocate(m.get(), cost, 5);
  PlannerState scene;
  scene.Allocate(m.get());
  Rollout(m.get(), d.get(), cost, scene, 0.0, x0.data(), RolloutWarmStart{.first = warmstart.data()}, [](int, const double*, double*) {},
          &trajectory);
  ASSERT_FALSE(trajectory.diverged);
  for (int t = 0; t < 5; ++t) {
    EXPECT_NEAR(trajectory.contact_force(t)[2], 0.5 * 9.81, 1e-2) << t;  // the floor carries the weight
    EXPECT_NEAR(trajectory.contact_force(t)[0], 0.0, 1e-6) << t;
  }
}

TEST(PolicyContactForce, InterpolatesBetweenKnotsAndSetZeroesIt) {
  const ModelPtr m = LoadBoxOnTheFloor();
  const int horizon = 3, nv = m->nv;
  Policy policy;
  policy.Allocate(m.get(), horizon);
  std::vector<double> states((horizon + 1) * StateDim(m.get()), 0.0);
  for (int k = 0; k <= horizon; ++k) states[k * StateDim(m.get()) + 3] = 1;  // unit quaternions
  const std::vector<double> controls(horizon * m->nu, 0.0);
  policy.Set(1.0, 0.01, states.data(), controls.data(), nullptr, 0, 1);
  std::vector<double> forces(horizon * nv, 0.0);
  for (int k = 0; k < horizon; ++k) forces[k * nv + 2] = 10.0 * k;  // 0, 10, 20 N on z
  policy.SetContactForces(forces.data());
  std::vector<double> f(nv);
  policy.PlannedContactForce(1.015, f.data());  // halfway between knots 1 and 2
  EXPECT_NEAR(f[2], 15.0, 1e-9);
  policy.PlannedContactForce(0.5, f.data());  // before the start: the first knot
  EXPECT_EQ(f[2], 0.0);
  policy.PlannedContactForce(2.0, f.data());  // after the end: the last running knot
  EXPECT_EQ(f[2], 20.0);
  // a new plan without contact forces has none
  policy.Set(1.0, 0.01, states.data(), controls.data(), nullptr, 0, 2);
  policy.PlannedContactForce(1.015, f.data());
  EXPECT_EQ(f[2], 0.0);
}

}  // namespace
}  // namespace dexmpc
