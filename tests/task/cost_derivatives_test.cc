// The cost's gradient against finite differences of its value: the lift task's, and the rotation
// task's (its yaw term) with the target turned away from the object.
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/core/state.h"
#include "dexmpc/task/cost_evaluator.h"
#include "dexmpc/task/task.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
const std::string kRotate = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_rotate/task.xml";

// x perturbed by eps along tangent direction i
std::vector<double> Perturb(const mjModel* m, const std::vector<double>& x, int i, double eps) {
  std::vector<double> out = x;
  std::vector<double> dq(m->nv, 0.0);
  if (i < m->nv) {
    dq[i] = eps;
    mj_integratePos(m, out.data(), dq.data(), 1.0);
  } else {
    out[m->nq + i - m->nv] += eps;
  }
  return out;
}

// A state near the lift's initial one, with the object raised and turned and fingers moved.
std::vector<double> TestState(const Task& task, unsigned seed) {
  const mjModel* m = task.model.get();
  std::vector<double> x(StateDim(m));
  task.InitialState(x.data());
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 0.05);
  for (int i = 0; i < 12; ++i) x[i] += n(rng);
  x[14] += 0.03;  // object z
  x[15] = 0.98; x[16] = 0.1; x[17] = -0.12; x[18] = 0.05;
  mju_normalize4(x.data() + 15);
  for (int i = m->nq; i < m->nq + m->nv; ++i) x[i] = n(rng);
  return x;
}

class CostDerivatives : public ::testing::TestWithParam<std::string> {};

TEST_P(CostDerivatives, GradientMatchesFiniteDifferences) {
  const Task task = LoadTask(GetParam());
  const mjModel* m = task.model.get();
  CostEvaluator evaluator(m, task.cost);
  // the target turned 50 degrees about the vertical (the rotation task's yaw term sees it)
  const int target = task.platform.target_mocap();
  ASSERT_GE(target, 0);
  const double vertical[3] = {0, 0, 1};
  mju_axisAngle2Quat(evaluator.data()->mocap_quat + 4 * target, vertical, 50 * mjPI / 180);
  for (unsigned seed : {1u, 2u, 3u}) {
    const std::vector<double> x = TestState(task, seed);
    std::vector<double> u(m->nu, 0.3);
    const CostEvaluation e = evaluator.Evaluate(x.data(), u.data());
    const double eps = 1e-6;
    for (int i = 0; i < TangentDim(m); ++i) {
      const double plus = evaluator.Value(Perturb(m, x, i, eps).data(), u.data());
      const double minus = evaluator.Value(Perturb(m, x, i, -eps).data(), u.data());
      EXPECT_NEAR(e.cx[i], (plus - minus) / (2 * eps), 1e-5 * (1 + std::abs(e.cx[i]))) << "x " << i;
    }
    for (int i = 0; i < m->nu; ++i) {
      std::vector<double> up = u, um = u;
      up[i] += eps;
      um[i] -= eps;
      const double fd = (evaluator.Value(x.data(), up.data()) - evaluator.Value(x.data(), um.data())) / (2 * eps);
      EXPECT_NEAR(e.cu[i], fd, 1e-6) << "u " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Tasks, CostDerivatives, ::testing::Values(kLift, kRotate),
                         [](const auto& info) { return info.index == 0 ? std::string("lift") : std::string("rotate"); });

}  // namespace
}  // namespace dexmpc
