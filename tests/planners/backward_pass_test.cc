#include "dexmpc/planners/ilqg/backward_pass.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <vector>

#include "dexmpc/numeric/box_qp.h"

#include "../common/allocation_counter.h"

namespace dexmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::MatrixXd Random(int rows, int cols, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return normal(rng); });
}

Eigen::MatrixXd RandomSpd(int n, std::mt19937& rng, double shift) {
  const Eigen::MatrixXd m = Random(n, n, rng);
  return m * m.transpose() / n + shift * Eigen::MatrixXd::Identity(n, n);
}

// A time-invariant linear-quadratic problem in deviation coordinates:
// dx' = A dx + B du, running cost 0.5 dx'Q dx + 0.5 du'R du + du'N dx + q'dx + r'du,
// final cost 0.5 dx'Qf dx + qf'dx.
struct LqProblem {
  int nx, nu, horizon;
  Eigen::MatrixXd A, B, Q, R, N, Qf;
  Eigen::VectorXd q, r, qf;
  std::vector<KnotDerivatives> knots;
  std::vector<Eigen::VectorXd> u_nominal;
};

LqProblem MakeLqProblem(int nx, int nu, int horizon, std::mt19937& rng) {
  LqProblem p;
  p.nx = nx;
  p.nu = nu;
  p.horizon = horizon;
  p.A = Eigen::MatrixXd::Identity(nx, nx) + Random(nx, nx, rng, 0.15);
  p.B = Random(nx, nu, rng, 0.5);
  p.Q = RandomSpd(nx, rng, 0.5);
  p.R = RandomSpd(nu, rng, 0.5);
  p.N = Random(nu, nx, rng, 0.1);
  p.Qf = RandomSpd(nx, rng, 1.0);
  p.q = Random(nx, 1, rng);
  p.r = Random(nu, 1, rng);
  p.qf = Random(nx, 1, rng);
  p.knots.resize(static_cast<std::size_t>(horizon + 1));
  for (int t = 0; t <= horizon; ++t) {
    KnotDerivatives& d = p.knots[static_cast<std::size_t>(t)];
    d.Allocate(nx, nu);
    if (t == horizon) {
      d.cx = p.qf;
      d.cxx = p.Qf;
    } else {
      d.A = p.A;
      d.B = p.B;
      d.cx = p.q;
      d.cu = p.r;
      d.cxx = p.Q;
      d.cuu = p.R;
      d.cux = p.N;
    }
  }
  for (int t = 0; t < horizon; ++t) p.u_nominal.push_back(Random(nu, 1, rng));
  return p;
}

// Independent affine finite-horizon Riccati recursion for the unconstrained problem:
// V_t(dx) = 0.5 dx'P_t dx + p_t'dx + const, du_t = k_t + K_t dx_t.
struct Riccati {
  std::vector<Eigen::MatrixXd> P, K;
  std::vector<Eigen::VectorXd> p, k;
  double dv1 = 0.0, dv2 = 0.0;
};

Riccati SolveRiccati(const LqProblem& lq) {
  Riccati out;
  const auto n = static_cast<std::size_t>(lq.horizon);
  out.P.resize(n + 1);
  out.p.resize(n + 1);
  out.K.resize(n);
  out.k.resize(n);
  out.P[n] = lq.Qf;
  out.p[n] = lq.qf;
  for (std::size_t t = n; t-- > 0;) {
    const Eigen::MatrixXd& P = out.P[t + 1];
    const Eigen::VectorXd& p = out.p[t + 1];
    const Eigen::MatrixXd S = lq.R + lq.B.transpose() * P * lq.B;
    const Eigen::MatrixXd M = lq.N + lq.B.transpose() * P * lq.A;
    const Eigen::VectorXd m = lq.r + lq.B.transpose() * p;
    const Eigen::LDLT<Eigen::MatrixXd> s_inv(S);
    out.K[t] = -s_inv.solve(M);
    out.k[t] = -s_inv.solve(m);
    out.P[t] = lq.Q + lq.A.transpose() * P * lq.A - M.transpose() * s_inv.solve(M);
    out.P[t] = 0.5 * (out.P[t] + out.P[t].transpose()).eval();
    out.p[t] = lq.q + lq.A.transpose() * p - M.transpose() * s_inv.solve(m);
    out.dv1 += out.k[t].dot(m);
    out.dv2 += 0.5 * out.k[t].dot(S * out.k[t]);
  }
  return out;
}

// Cost of rolling out the affine policy du_t = alpha k_t + K_t dx_t (unclamped) from x0 on the
// LQ problem.
double RolloutCost(const LqProblem& lq, const BackwardPass& pass, double alpha,
                   const Eigen::VectorXd& x0) {
  Eigen::VectorXd x = x0;
  double cost = 0.0;
  for (int t = 0; t < lq.horizon; ++t) {
    const auto i = static_cast<std::size_t>(t);
    const Eigen::VectorXd u = alpha * pass.feedforward()[i] + pass.feedback()[i] * x;
    cost +=
        0.5 * x.dot(lq.Q * x) + 0.5 * u.dot(lq.R * u) + u.dot(lq.N * x) + lq.q.dot(x) + lq.r.dot(u);
    x = (lq.A * x + lq.B * u).eval();
  }
  return cost + 0.5 * x.dot(lq.Qf * x) + lq.qf.dot(x);
}

double RelativeError(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected) {
  return (actual - expected).norm() / (1.0 + expected.norm());
}

TEST(BackwardPassTest, UnconstrainedMatchesRiccati) {
  std::mt19937 rng(42);
  const int sizes[][3] = {{1, 1, 1}, {4, 2, 20}, {6, 3, 30}, {3, 3, 10}};
  for (const auto& size : sizes) {
    const LqProblem lq = MakeLqProblem(size[0], size[1], size[2], rng);
    const Riccati expected = SolveRiccati(lq);
    BackwardPass pass;
    pass.Allocate(lq.nx, lq.nu, lq.horizon);
    const Eigen::VectorXd inf = Eigen::VectorXd::Constant(lq.nu, kInf);
    ASSERT_TRUE(pass.Compute(lq.knots, lq.u_nominal, -inf, inf, 0.0));
    EXPECT_EQ(pass.failed_knot(), -1);
    EXPECT_EQ(pass.num_clamped(), 0);
    for (int t = 0; t < lq.horizon; ++t) {
      const auto i = static_cast<std::size_t>(t);
      EXPECT_LT(RelativeError(pass.feedback()[i], expected.K[i]), 1e-8) << "K at t=" << t;
      EXPECT_LT(RelativeError(pass.feedforward()[i], expected.k[i]), 1e-8) << "k at t=" << t;
      EXPECT_GT(expected.k[i].norm(), 1e-3);  // the linear terms make k non-trivial
    }
    for (int t = 0; t <= lq.horizon; ++t) {
      const auto i = static_cast<std::size_t>(t);
      EXPECT_LT(RelativeError(pass.value_hessian(t), expected.P[i]), 1e-8) << "Vxx t=" << t;
      EXPECT_LT(RelativeError(pass.value_gradient(t), expected.p[i]), 1e-8) << "Vx t=" << t;
    }
    EXPECT_NEAR(pass.dv1(), expected.dv1, 1e-8 * (1.0 + std::abs(expected.dv1)));
    EXPECT_NEAR(pass.dv2(), expected.dv2, 1e-8 * (1.0 + std::abs(expected.dv2)));
    EXPECT_LT(pass.dv1(), 0.0);
    EXPECT_GT(pass.dv2(), 0.0);

    // on an LQ problem the predicted change alpha dv1 + alpha^2 dv2 is exact
    for (const double alpha : {1.0, 0.5, 0.1}) {
      const double predicted = alpha * pass.dv1() + alpha * alpha * pass.dv2();
      EXPECT_NEAR(RolloutCost(lq, pass, alpha, Eigen::VectorXd::Zero(lq.nx)), predicted,
                  1e-8 * (1.0 + std::abs(predicted)));
      EXPECT_DOUBLE_EQ(pass.ExpectedReduction(alpha), -predicted);
    }

    // a second pass (warm-started from the first) gives the same answer
    ASSERT_TRUE(pass.Compute(lq.knots, lq.u_nominal, -inf, inf, 0.0));
    EXPECT_LT(RelativeError(pass.feedforward()[0], expected.k[0]), 1e-8);
  }
}

TEST(BackwardPassTest, BoundsAreRespectedAndClampedGainsAreZero) {
  std::mt19937 rng(7);
  const LqProblem lq = MakeLqProblem(5, 3, 25, rng);
  const Eigen::Vector3d lower(-0.4, -kInf, -0.2), upper(0.3, 0.5, kInf);
  BackwardPass pass;
  pass.Allocate(lq.nx, lq.nu, lq.horizon);
  for (const double mu : {0.0, 2.0}) {
    SCOPED_TRACE(testing::Message() << "mu=" << mu);
    ASSERT_TRUE(pass.Compute(lq.knots, lq.u_nominal, lower, upper, mu));
    int clamped = 0;
    for (int t = 0; t < lq.horizon; ++t) {
      const auto i = static_cast<std::size_t>(t);
      const Eigen::VectorXd u = lq.u_nominal[i] + pass.feedforward()[i];
      for (int j = 0; j < lq.nu; ++j) {
        EXPECT_GE(u(j), lower(j) - 1e-12) << "t=" << t << " j=" << j;
        EXPECT_LE(u(j), upper(j) + 1e-12) << "t=" << t << " j=" << j;
        const bool at_bound =
            std::abs(u(j) - lower(j)) < 1e-12 || std::abs(u(j) - upper(j)) < 1e-12;
        if (at_bound) {
          ++clamped;
          EXPECT_EQ(pass.feedback()[i].row(j).norm(), 0.0) << "t=" << t << " j=" << j;
        } else {
          EXPECT_GT(pass.feedback()[i].row(j).norm(), 0.0) << "t=" << t << " j=" << j;
        }
      }
    }
    EXPECT_GT(clamped, 5);  // the bounds are active somewhere
    EXPECT_EQ(pass.num_clamped(), clamped);

    // at the last knot Vxx = Qf and Vx = qf, so the regularized QP is known here: k satisfies
    // its KKT conditions and the free rows of K equal -Quu~_ff^{-1} Qux~_f
    const auto last = static_cast<std::size_t>(lq.horizon - 1);
    const Eigen::MatrixXd vxx_reg = lq.Qf + mu * Eigen::MatrixXd::Identity(lq.nx, lq.nx);
    const Eigen::MatrixXd quu = lq.R + lq.B.transpose() * vxx_reg * lq.B;
    const Eigen::MatrixXd qux = lq.N + lq.B.transpose() * vxx_reg * lq.A;
    const Eigen::VectorXd qu = lq.r + lq.B.transpose() * lq.qf;
    const Eigen::VectorXd& k = pass.feedforward()[last];
    const Eigen::VectorXd grad = quu * k + qu;
    const Eigen::VectorXd u = lq.u_nominal[last] + k;
    std::vector<int> free_rows;
    for (int j = 0; j < lq.nu; ++j) {
      if (std::abs(u(j) - lower(j)) < 1e-12) {
        EXPECT_GT(grad(j), 0.0);
      } else if (std::abs(u(j) - upper(j)) < 1e-12) {
        EXPECT_LT(grad(j), 0.0);
      } else {
        EXPECT_NEAR(grad(j), 0.0, 1e-8);
        free_rows.push_back(j);
      }
    }
    const int nf = static_cast<int>(free_rows.size());
    Eigen::MatrixXd quu_ff(nf, nf), qux_f(nf, lq.nx);
    for (int a = 0; a < nf; ++a) {
      for (int b = 0; b < nf; ++b) quu_ff(a, b) = quu(free_rows[a], free_rows[b]);
      qux_f.row(a) = qux.row(free_rows[a]);
    }
    const Eigen::MatrixXd gain_free = -quu_ff.llt().solve(qux_f);
    for (int a = 0; a < nf; ++a) {
      EXPECT_LT((pass.feedback()[last].row(free_rows[a]) - gain_free.row(a)).norm(), 1e-10);
    }
  }
}

TEST(BackwardPassTest, ValueIsThatOfThePolicyWithRegularizationAndBounds) {
  // the value update uses the unregularized Q terms, so Vx, Vxx and dv describe the exact cost
  // of the computed (regularized, clamped) affine policy: from any x0 the rollout costs
  // 0.5 x0'Vxx x0 + Vx'x0 + dv1 + dv2
  std::mt19937 rng(17);
  const LqProblem lq = MakeLqProblem(5, 3, 20, rng);
  const Eigen::Vector3d lower(-0.3, -0.5, -kInf), upper(0.4, kInf, 0.1);
  BackwardPass pass;
  pass.Allocate(lq.nx, lq.nu, lq.horizon);
  for (const double mu : {0.0, 0.5, 10.0}) {
    ASSERT_TRUE(pass.Compute(lq.knots, lq.u_nominal, lower, upper, mu));
    EXPECT_GT(pass.num_clamped(), 0);
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd x0 = trial == 0 ? Eigen::VectorXd::Zero(lq.nx) : Random(lq.nx, 1, rng);
      const double predicted = 0.5 * x0.dot(pass.value_hessian(0) * x0) +
                               pass.value_gradient(0).dot(x0) + pass.dv1() + pass.dv2();
      EXPECT_NEAR(RolloutCost(lq, pass, 1.0, x0), predicted, 1e-8 * (1.0 + std::abs(predicted)))
          << "mu=" << mu << " trial=" << trial;
    }
  }
}

TEST(BackwardPassTest, NonPositiveDefiniteQuuFailsUntilRegularized) {
  std::mt19937 rng(11);
  LqProblem lq = MakeLqProblem(4, 2, 15, rng);
  // cuu more negative than B'Qf B is positive: Quu is indefinite at the first knot processed
  const double curvature = (lq.B.transpose() * lq.Qf * lq.B).norm();
  for (int t = 0; t < lq.horizon; ++t) {
    lq.knots[static_cast<std::size_t>(t)].cuu =
        -(curvature + 1.0) * Eigen::MatrixXd::Identity(lq.nu, lq.nu);
  }
  const Eigen::VectorXd inf = Eigen::VectorXd::Constant(lq.nu, kInf);
  BackwardPass pass;
  pass.Allocate(lq.nx, lq.nu, lq.horizon);
  EXPECT_FALSE(pass.Compute(lq.knots, lq.u_nominal, -inf, inf, 0.0));
  EXPECT_EQ(pass.failed_knot(), lq.horizon - 1);
  EXPECT_TRUE(pass.Compute(lq.knots, lq.u_nominal, -inf, inf, 1e4));
  EXPECT_EQ(pass.failed_knot(), -1);
  for (const auto& k : pass.feedforward()) EXPECT_TRUE(k.allFinite());
  for (const auto& gain : pass.feedback()) EXPECT_TRUE(gain.allFinite());
}

TEST(BackwardPassTest, RegularizationShrinksTheStep) {
  std::mt19937 rng(13);
  const LqProblem lq = MakeLqProblem(4, 2, 10, rng);
  const Eigen::VectorXd inf = Eigen::VectorXd::Constant(lq.nu, kInf);
  BackwardPass pass;
  pass.Allocate(lq.nx, lq.nu, lq.horizon);
  ASSERT_TRUE(pass.Compute(lq.knots, lq.u_nominal, -inf, inf, 0.0));
  const double plain = pass.feedforward().back().norm();
  ASSERT_TRUE(pass.Compute(lq.knots, lq.u_nominal, -inf, inf, 100.0));
  EXPECT_LT(pass.feedforward().back().norm(), plain);
}

TEST(BackwardPassTest, RejectsWrongSizes) {
  std::mt19937 rng(1);
  const LqProblem lq = MakeLqProblem(3, 2, 5, rng);
  BackwardPass pass;
  pass.Allocate(lq.nx, lq.nu, lq.horizon + 1);
  const Eigen::VectorXd inf = Eigen::VectorXd::Constant(lq.nu, kInf);
  EXPECT_THROW(pass.Compute(lq.knots, lq.u_nominal, -inf, inf, 0.0), std::invalid_argument);
  pass.Allocate(lq.nx, lq.nu, lq.horizon);
  EXPECT_THROW(pass.Compute(lq.knots, lq.u_nominal, -inf, inf, -1.0), std::invalid_argument);
}

TEST(BackwardPassTest, AllocationCounterSeesEigenAndStdAllocations) {
  // the counter must be able to see both kinds, or the next test proves nothing
  g_allocations = 0;
  g_counting = true;
  {
    const Eigen::MatrixXd m = Eigen::MatrixXd::Zero(30, 30);
    (void)m;
  }
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0);
  g_allocations = 0;
  g_counting = true;
  {
    std::vector<double> v(100);
    (void)v;
  }
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0);
}

TEST(BackwardPassTest, ComputeDoesNotAllocate) {
  std::mt19937 rng(21);
  // a size where Eigen uses its blocked matrix products, with bounds active and mu > 0
  const LqProblem lq = MakeLqProblem(40, 12, 30, rng);
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(lq.nu, -0.3);
  const Eigen::VectorXd upper = Eigen::VectorXd::Constant(lq.nu, 0.2);
  BackwardPass pass;
  pass.Allocate(lq.nx, lq.nu, lq.horizon);
  for (const double mu : {0.0, 1e-3}) {
    g_allocations = 0;
    g_counting = true;
    const bool ok = pass.Compute(lq.knots, lq.u_nominal, lower, upper, mu);
    g_counting = false;
    EXPECT_TRUE(ok);
    EXPECT_EQ(g_allocations.load(), 0) << "mu=" << mu;
  }
  EXPECT_GT(pass.num_clamped(), 0);

  // the failing path does not allocate either
  LqProblem bad = MakeLqProblem(4, 2, 5, rng);
  for (auto& d : bad.knots) d.cuu = -5.0 * Eigen::MatrixXd::Identity(2, 2);
  pass.Allocate(bad.nx, bad.nu, bad.horizon);
  // plain vectors: an expression such as -inf would make Eigen::Ref build a heap temporary
  const Eigen::VectorXd upper_inf = Eigen::VectorXd::Constant(2, kInf);
  const Eigen::VectorXd lower_inf = -upper_inf;
  g_allocations = 0;
  g_counting = true;
  const bool ok = pass.Compute(bad.knots, bad.u_nominal, lower_inf, upper_inf, 0.0);
  g_counting = false;
  EXPECT_FALSE(ok);
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace dexmpc
