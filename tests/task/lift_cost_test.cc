// The lift task's cost equals a hand computation of the paper's eq. 3-7 (with this task's weights)
// from the model's kinematics, at three hand-built states.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dexmpc/core/state.h"
#include "dexmpc/task/cost_evaluator.h"
#include "dexmpc/task/task.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

double Weight(const Cost& cost, const std::string& name) {
  for (const CostTerm& t : cost.terms()) {
    if (t.name == name) return t.weight;
  }
  ADD_FAILURE() << "no term " << name;
  return 0;
}

// l = w_u u'u + w_t sum_i |tip_i - grasp_i|~ + |xy - target xy|~ + tilt~ + |z - target z|~,
// each ~ the smooth form with the task's p.
double HandCost(const mjModel* m, const double* x, const double* u, const Cost& cost) {
  DataPtr d = MakeData(m);
  SetState(m, d.get(), x);
  mj_kinematics(m, d.get());
  const int object = mj_name2id(m, mjOBJ_SITE, "object_center");
  const int target = mj_name2id(m, mjOBJ_BODY, "target");
  const double* p = d->site_xpos + 3 * object;
  const double* t = d->xpos + 3 * target;
  const double dx = p[0] - t[0], dy = p[1] - t[1], dz = p[2] - t[2];
  const double c1 = std::sqrt(dx * dx + dy * dy + 0.002 * 0.002) - 0.002;
  const double* zaxis_mat = d->site_xmat + 9 * object;
  const double zx = zaxis_mat[2], zy = zaxis_mat[5], zz = zaxis_mat[8];
  const double c2 = std::atan2(std::sqrt(zx * zx + zy * zy + 0.01 * 0.01) - 0.01, zz);
  const double c3 = std::sqrt(dz * dz + 0.002 * 0.002) - 0.002;
  double ct = 0;
  for (int i = 0; i < 4; ++i) {
    const double* tip = d->site_xpos + 3 * mj_name2id(m, mjOBJ_SITE, ("arm" + std::to_string(i) + "_tip").c_str());
    const double* grasp = d->site_xpos + 3 * mj_name2id(m, mjOBJ_SITE, ("object_grasp" + std::to_string(i)).c_str());
    double sq = 0.002 * 0.002;
    for (int k = 0; k < 3; ++k) sq += (tip[k] - grasp[k]) * (tip[k] - grasp[k]);
    ct += std::sqrt(sq) - 0.002;
  }
  double uu = 0;
  for (int i = 0; i < m->nu; ++i) uu += u[i] * u[i];
  return Weight(cost, "control") * uu + Weight(cost, "finger0") * ct + c1 + c2 + c3;
}

TEST(LiftCost, EqualsHandComputationOfTheEquations) {
  const Task task = LoadTask(kLift);
  const mjModel* m = task.model.get();
  // the fingertip terms share one weight, the object terms have weight 1 (eq. 7)
  for (const char* name : {"finger1", "finger2", "finger3"}) EXPECT_EQ(Weight(task.cost, name), Weight(task.cost, "finger0"));
  for (const char* name : {"planar", "tilt", "height"}) EXPECT_EQ(Weight(task.cost, name), 1.0);
  CostEvaluator evaluator(m, task.cost);
  std::vector<double> x(StateDim(m));
  std::vector<double> u(m->nu);
  for (int state = 0; state < 3; ++state) {
    task.InitialState(x.data());
    for (int i = 0; i < m->nu; ++i) u[i] = 0.1 * (i - 5) * state;
    if (state >= 1) {
      // object lifted 2 cm, moved 1.5 cm, tilted 20 degrees about an oblique axis
      x[12] += 0.015;
      x[14] += 0.02;
      const double axis[3] = {0.6, 0.8, 0};
      mju_axisAngle2Quat(x.data() + 15, axis, 20 * std::numbers::pi / 180);
    }
    if (state == 2) {
      for (int i = 0; i < 12; ++i) x[i] += 0.05 * ((i % 3) - 1);
    }
    const double value = evaluator.Value(x.data(), u.data());
    EXPECT_NEAR(value, HandCost(m, x.data(), u.data(), task.cost), 1e-9) << "state " << state;
  }
}

// The damped variant is the lift task plus w_v |v|^2 on the object's velocity.
TEST(LiftCost, DampedVariantAddsTheObjectsSquaredSpeed) {
  const Task plain = LoadTask(kLift);
  const Task damped = LoadTask(std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task_damped.xml");
  ASSERT_EQ(damped.cost.num_terms(), plain.cost.num_terms() + 1);
  EXPECT_EQ(Weight(damped.cost, "velocity"), 1.0);
  EXPECT_EQ(damped.world_path, plain.world_path);
  const mjModel* m = damped.model.get();
  CostEvaluator damped_cost(m, damped.cost);
  CostEvaluator plain_cost(plain.model.get(), plain.cost);
  std::vector<double> x(StateDim(m)), u(m->nu, 0.1);
  damped.InitialState(x.data());
  const int dof = m->nq + m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "object")];
  const double v[3] = {0.1, -0.2, 0.3};
  for (int k = 0; k < 3; ++k) x[dof + k] = v[k];
  x[dof + 3] = 1.0;  // turning about x: no linear velocity at the centre
  const double expected = 0.01 + 0.04 + 0.09;
  EXPECT_NEAR(damped_cost.Value(x.data(), u.data()) - plain_cost.Value(x.data(), u.data()), expected, 1e-12);
}

}  // namespace
}  // namespace dexmpc
