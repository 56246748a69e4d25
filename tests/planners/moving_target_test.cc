// A target that moves on a known path (PlannerState::mocap_vel): rollouts put it where it is at
// each knot's time, and the planner plans to meet it there rather than where it was at the plan's
// start. The task (tests/common/follower_task.xml): a 1 kg slider pushed by a motor follows a
// mocap target along its axis.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/planners/ilqg/ilqg_planner.h"
#include "dexmpc/planners/ilqg/rollout.h"

namespace dexmpc {
namespace {

const std::string kFollowerTask = std::string(DEXMPC_SOURCE_DIR) + "/tests/common/follower_task.xml";

constexpr double kSpeed = 0.2;  // the target's, along x (m/s)

class MovingTarget : public ::testing::Test {
 protected:
  MovingTarget() {
    task_ = LoadTask(kFollowerTask);
    start_.Allocate(task_.model.get());
    start_.time = 1.0;  // not zero: the target moves from its position at the state's time
  }
  // The planner's plan after `iterations` from the start state with the target at speed v.
  Trajectory PlanWithTargetSpeed(double v, int iterations) {
    IlqgPlanner planner(task_, ReadIlqgSettings(task_.model.get(), task_.path), 1);
    PlannerState state;
    start_.CopyTo(&state);
    state.mocap_vel[0] = v;
    planner.SetState(state);
    for (int i = 0; i < iterations; ++i) planner.Iterate();
    return planner.nominal();
  }

  Task task_;
  PlannerState start_;
};

TEST_F(MovingTarget, RolloutsPutTheTargetWhereItIsAtEachKnot) {
  const mjModel* m = task_.model.get();
  const DataPtr d = MakeData(m);
  PlannerState scene;
  start_.CopyTo(&scene);
  scene.mocap_pos[1] = 0.05;  // off the cart's axis, so the target's residual is not the cart's
  scene.mocap_vel[0] = kSpeed;
  Trajectory trajectory;
  trajectory.Allocate(m, task_.cost, 30);
  const std::vector<double> zeros(m->nv, 0.0);
  Rollout(m, d.get(), task_.cost, scene, scene.time, scene.state.data(), RolloutWarmStart{.first = zeros.data()},
          [](int, const double*, double* u) { u[0] = 0; }, &trajectory);
  ASSERT_FALSE(trajectory.diverged);
  // the cart stays at 0; the target is at v t at knot t, so the residual cart - target is -v t
  for (int t = 0; t <= trajectory.horizon; ++t) {
    EXPECT_NEAR(trajectory.residual(t)[0], -kSpeed * t * m->opt.timestep, 1e-12) << "knot " << t;
  }
}

TEST_F(MovingTarget, ThePlanMeetsTheTargetWhereItWillBe) {
  const double horizon_s = 30 * task_.model->opt.timestep;
  const Trajectory moving = PlanWithTargetSpeed(kSpeed, 10);
  const Trajectory still = PlanWithTargetSpeed(0.0, 10);
  const int n = moving.horizon;
  // still: the cart stays by the target; moving: it ends near the target's position at the
  // horizon's end (it starts behind, at rest, so it catches up over the horizon) and going its way
  EXPECT_LT(std::abs(still.state(n)[0]), 1e-3);
  EXPECT_NEAR(moving.state(n)[0], kSpeed * horizon_s, 0.1 * kSpeed * horizon_s);
  EXPECT_NEAR(moving.state(n)[1], kSpeed, 0.2 * kSpeed);
}

}  // namespace
}  // namespace dexmpc
