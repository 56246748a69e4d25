#include "dexmpc/numeric/box_qp.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "dexmpc/numeric/cholesky.h"

namespace dexmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Problem {
  Eigen::MatrixXd H;
  Eigen::VectorXd g, lower, upper;
};

double Objective(const Problem& p, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(p.H * x) + p.g.dot(x);
}

// A random strictly convex problem of dimension n. Each bound is infinite with probability
// 0.2; the box is [a, b] with a, b uniform in [-2, 2] and ordered, so it may or may not hold the
// origin. With `interior`, bounds are widened until the unconstrained optimum is strictly inside.
Problem RandomProblem(int n, std::mt19937& rng, bool interior) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  std::bernoulli_distribution infinite(0.2);
  Problem p;
  const Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
  p.H = m * m.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  p.g = Eigen::VectorXd::NullaryExpr(n, [&] { return 3.0 * normal(rng); });
  p.lower.resize(n);
  p.upper.resize(n);
  for (int i = 0; i < n; ++i) {
    double a = uniform(rng), b = uniform(rng);
    if (a > b) std::swap(a, b);
    p.lower(i) = infinite(rng) ? -kInf : a;
    p.upper(i) = infinite(rng) ? kInf : b;
  }
  if (interior) {
    const Eigen::VectorXd x_star = -p.H.ldlt().solve(p.g);
    for (int i = 0; i < n; ++i) {
      p.lower(i) = std::min(p.lower(i), x_star(i) - 0.5);
      p.upper(i) = std::max(p.upper(i), x_star(i) + 0.5);
    }
  }
  return p;
}

// Exhaustive solution: every coordinate is free, at its lower or at its upper bound (3^n
// faces); on each face the equality-constrained minimizer is computed and the feasible one with
// the lowest objective is kept. `active` counts the coordinates held at a bound in it.
Eigen::VectorXd BruteForce(const Problem& p, int* active) {
  const int n = static_cast<int>(p.g.size());
  int faces = 1;
  for (int i = 0; i < n; ++i) faces *= 3;
  Eigen::VectorXd best;
  double best_value = kInf;
  for (int code = 0; code < faces; ++code) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<int> free_set;
    bool skip = false;
    int c = code, held = 0;
    for (int i = 0; i < n; ++i, c /= 3) {
      const int which = c % 3;
      if (which == 0) {
        free_set.push_back(i);
      } else {
        x(i) = which == 1 ? p.lower(i) : p.upper(i);
        if (!std::isfinite(x(i))) skip = true;
        ++held;
      }
    }
    if (skip) continue;
    const int nf = static_cast<int>(free_set.size());
    if (nf > 0) {
      Eigen::MatrixXd hff(nf, nf);
      Eigen::VectorXd rhs(nf);
      for (int a = 0; a < nf; ++a) {
        for (int b = 0; b < nf; ++b) hff(a, b) = p.H(free_set[a], free_set[b]);
        rhs(a) = -p.g(free_set[a]);
        for (int j = 0; j < n; ++j) {
          if (std::find(free_set.begin(), free_set.end(), j) == free_set.end()) {
            rhs(a) -= p.H(free_set[a], j) * x(j);
          }
        }
      }
      const Eigen::VectorXd xf = hff.ldlt().solve(rhs);
      for (int a = 0; a < nf; ++a) x(free_set[a]) = xf(a);
    }
    bool feasible = true;
    for (int i = 0; i < n; ++i) {
      if (x(i) < p.lower(i) - 1e-12 || x(i) > p.upper(i) + 1e-12) feasible = false;
    }
    if (!feasible) continue;
    const double value = Objective(p, x);
    if (value < best_value) {
      best_value = value;
      best = x;
      *active = held;
    }
  }
  return best;
}

// First-order optimality of x for the box problem.
void ExpectKkt(const Problem& p, const Eigen::VectorXd& x, double tol) {
  const Eigen::VectorXd grad = p.H * x + p.g;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    EXPECT_GE(x(i), p.lower(i) - tol);
    EXPECT_LE(x(i), p.upper(i) + tol);
    if (x(i) > p.lower(i) + tol && x(i) < p.upper(i) - tol) {
      EXPECT_NEAR(grad(i), 0.0, tol) << "interior coordinate " << i;
    } else if (x(i) <= p.lower(i) + tol) {
      EXPECT_GE(grad(i), -tol) << "at lower " << i;
    } else {
      EXPECT_LE(grad(i), tol) << "at upper " << i;
    }
  }
}

bool Converged(BoxQPStatus s) {
  return s == BoxQPStatus::kSmallGradient || s == BoxQPStatus::kSmallImprovement ||
         s == BoxQPStatus::kAllClamped;
}

TEST(CholeskyTest, FactorsAndSolvesABlockInPlace) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int n = 1; n <= 8; ++n) {
    const Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
    const Eigen::MatrixXd a = m * m.transpose() + Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
    // factor inside a larger buffer, as BoxQP does
    Eigen::MatrixXd storage = Eigen::MatrixXd::Constant(n + 3, n + 3, 99.0);
    storage.topLeftCorner(n, n) = a;
    ASSERT_TRUE(CholeskyFactorInPlace(storage.topLeftCorner(n, n)));
    const Eigen::MatrixXd l = storage.topLeftCorner(n, n).triangularView<Eigen::Lower>();
    EXPECT_LT((l * l.transpose() - a).norm(), 1e-12 * a.norm());
    Eigen::VectorXd x = b;
    CholeskySolveInPlace(storage.topLeftCorner(n, n), x);
    EXPECT_LT((a * x - b).norm(), 1e-10);
    EXPECT_EQ(storage(n, n), 99.0);  // outside the block: untouched
  }
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;
  Eigen::MatrixXd copy = indefinite;
  EXPECT_FALSE(CholeskyFactorInPlace(copy));
  Eigen::MatrixXd nan = Eigen::MatrixXd::Constant(1, 1, std::nan(""));
  EXPECT_FALSE(CholeskyFactorInPlace(nan));
}

TEST(BoxQPTest, MatchesBruteForceOnRandomProblems) {
  std::mt19937 rng(12345);
  BoxQP qp;
  int with_active = 0, without_active = 0;
  for (int n = 1; n <= 5; ++n) {
    qp.Allocate(n);
    for (int trial = 0; trial < 300; ++trial) {
      const bool interior = trial % 5 == 0;
      const Problem p = RandomProblem(n, rng, interior);
      int active = 0;
      const Eigen::VectorXd expected = BruteForce(p, &active);
      ASSERT_EQ(expected.size(), n);
      ExpectKkt(p, expected, 1e-8);  // the reference itself is optimal
      (active > 0 ? with_active : without_active)++;
      if (interior) {
        EXPECT_EQ(active, 0);
      }

      const BoxQPStatus status = qp.Solve(p.H, p.g, p.lower, p.upper, Eigen::VectorXd::Zero(n));
      EXPECT_TRUE(Converged(status))
          << "n=" << n << " trial=" << trial << " status=" << static_cast<int>(status);
      EXPECT_LT((qp.solution() - expected).cwiseAbs().maxCoeff(), 1e-6)
          << "n=" << n << " trial=" << trial << "\nqp: " << qp.solution().transpose()
          << "\nbrute: " << expected.transpose();
      EXPECT_NEAR(qp.objective(), Objective(p, qp.solution()), 1e-9);
      EXPECT_LE(qp.iterations(), BoxQPSettings{}.max_iterations);
      // free-set bookkeeping agrees with the point
      int counted = 0;
      for (int i = 0; i < n; ++i) counted += qp.is_free(i);
      EXPECT_EQ(counted, qp.num_free());
    }
  }
  // both kinds of cases were exercised
  EXPECT_GT(with_active, 300);
  EXPECT_GT(without_active, 300);
}

TEST(BoxQPTest, InteriorOptimumIsTheNewtonPoint) {
  std::mt19937 rng(3);
  for (int n = 1; n <= 5; ++n) {
    const Problem p = RandomProblem(n, rng, /*interior=*/true);
    BoxQP qp;
    qp.Allocate(n);
    const BoxQPStatus status = qp.Solve(p.H, p.g, p.lower, p.upper, Eigen::VectorXd::Zero(n));
    EXPECT_EQ(status, BoxQPStatus::kSmallGradient);
    EXPECT_EQ(qp.num_free(), n);
    const Eigen::VectorXd x_star = -p.H.llt().solve(p.g);
    EXPECT_LT((qp.solution() - x_star).norm(), 1e-9);
  }
}

TEST(BoxQPTest, UnboundedCoordinatesAndFixedCoordinate) {
  // x0 free in (-inf, inf), x1 fixed by lower == upper, x2 bounded above only
  Problem p;
  p.H = Eigen::Matrix3d{{2.0, 0.5, 0.0}, {0.5, 1.0, 0.3}, {0.0, 0.3, 1.5}};
  p.g = Eigen::Vector3d(1.0, -4.0, -3.0);
  p.lower = Eigen::Vector3d(-kInf, 0.7, -kInf);
  p.upper = Eigen::Vector3d(kInf, 0.7, 1.0);
  BoxQP qp;
  qp.Allocate(3);
  const BoxQPStatus status = qp.Solve(p.H, p.g, p.lower, p.upper, Eigen::Vector3d(5, 5, 5));
  EXPECT_TRUE(Converged(status));
  int active = 0;
  EXPECT_LT((qp.solution() - BruteForce(p, &active)).norm(), 1e-8);
  EXPECT_EQ(qp.solution()(1), 0.7);
  EXPECT_FALSE(qp.is_free(1));
}

TEST(BoxQPTest, FreeSetFactorSolves) {
  std::mt19937 rng(99);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 5;
  BoxQP qp;
  qp.Allocate(n);
  int checked = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Problem p = RandomProblem(n, rng, false);
    ASSERT_FALSE(IsFailure(qp.Solve(p.H, p.g, p.lower, p.upper, Eigen::VectorXd::Zero(n))));
    const auto free_indices = qp.free_indices();
    const int nf = qp.num_free();
    if (nf == 0 || nf == n) continue;
    ++checked;
    Eigen::MatrixXd hff(nf, nf);
    for (int a = 0; a < nf; ++a) {
      for (int b = 0; b < nf; ++b) hff(a, b) = p.H(free_indices[a], free_indices[b]);
    }
    // the factor reproduces H_ff
    const Eigen::MatrixXd l = qp.free_factor().triangularView<Eigen::Lower>();
    EXPECT_LT((l * l.transpose() - hff).norm(), 1e-10);

    const Eigen::MatrixXd rhs = Eigen::MatrixXd::NullaryExpr(n, 3, [&] { return normal(rng); });
    Eigen::MatrixXd out(n, 3);
    qp.SolveFree(rhs, out);
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd rhs_f(nf);
      for (int a = 0; a < nf; ++a) rhs_f(a) = rhs(free_indices[a], c);
      const Eigen::VectorXd y = hff.llt().solve(rhs_f);
      for (int a = 0; a < nf; ++a) EXPECT_NEAR(out(free_indices[a], c), y(a), 1e-10);
      for (int i = 0; i < n; ++i) {
        if (!qp.is_free(i)) {
          EXPECT_EQ(out(i, c), 0.0);
        }
      }
    }
    // in place and with a vector
    Eigen::VectorXd v = rhs.col(0);
    qp.SolveFree(v, v);
    EXPECT_LT((v - out.col(0)).norm(), 1e-12);
  }
  EXPECT_GT(checked, 10);
}

TEST(BoxQPTest, ReportsNonPositiveDefiniteHessian) {
  BoxQP qp;
  qp.Allocate(2);
  const Eigen::Matrix2d h{{1.0, 0.0}, {0.0, -1.0}};
  const Eigen::Vector2d g(1.0, 1.0);
  const Eigen::Vector2d inf(kInf, kInf);
  EXPECT_EQ(qp.Solve(h, g, -inf, inf, Eigen::Vector2d::Zero()),
            BoxQPStatus::kHessianNotPositiveDefinite);
  EXPECT_TRUE(IsFailure(BoxQPStatus::kHessianNotPositiveDefinite));

  // started at x1 = upper, where the gradient -x1 + 1 pushes outward: the negative-curvature
  // coordinate stays clamped and H_ff = [1] is positive definite
  const Eigen::Vector2d lower(-kInf, -3.0), upper(kInf, 2.0);
  const BoxQPStatus status = qp.Solve(h, g, lower, upper, Eigen::Vector2d(0.0, 5.0));
  EXPECT_EQ(status, BoxQPStatus::kSmallGradient);
  EXPECT_NEAR(qp.solution()(0), -1.0, 1e-12);
  EXPECT_EQ(qp.solution()(1), 2.0);
  EXPECT_FALSE(qp.is_free(1));
}

TEST(BoxQPTest, WarmStartOutsideTheBox) {
  std::mt19937 rng(2024);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int n = 1; n <= 5; ++n) {
    BoxQP qp;
    qp.Allocate(n);
    for (int trial = 0; trial < 40; ++trial) {
      const Problem p = RandomProblem(n, rng, false);
      const Eigen::VectorXd x0 =
          Eigen::VectorXd::NullaryExpr(n, [&] { return 50.0 * normal(rng); });
      const BoxQPStatus status = qp.Solve(p.H, p.g, p.lower, p.upper, x0);
      EXPECT_TRUE(Converged(status));
      int active = 0;
      EXPECT_LT((qp.solution() - BruteForce(p, &active)).cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_TRUE((qp.solution().array() >= p.lower.array()).all());
      EXPECT_TRUE((qp.solution().array() <= p.upper.array()).all());
    }
  }
}

TEST(BoxQPTest, AllClamped) {
  BoxQP qp;
  qp.Allocate(2);
  const Eigen::Matrix2d h = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d g(10.0, -10.0);  // pushes x0 down and x1 up
  const BoxQPStatus status =
      qp.Solve(h, g, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1), Eigen::Vector2d::Zero());
  EXPECT_EQ(status, BoxQPStatus::kAllClamped);
  EXPECT_EQ(qp.num_free(), 0);
  EXPECT_EQ(qp.solution(), Eigen::Vector2d(-1, 1));
  Eigen::Vector2d out(3.0, 4.0);
  qp.SolveFree(out, out);
  EXPECT_EQ(out, Eigen::Vector2d::Zero());
}

TEST(BoxQPTest, MaxIterationsStillDescribesTheReturnedPoint) {
  std::mt19937 rng(5);
  const Problem p = RandomProblem(5, rng, false);
  BoxQP qp;
  qp.Allocate(5);
  BoxQPSettings settings;
  settings.max_iterations = 1;
  const BoxQPStatus status =
      qp.Solve(p.H, p.g, p.lower, p.upper, Eigen::VectorXd::Zero(5), settings);
  EXPECT_LE(qp.iterations(), 1);
  if (status == BoxQPStatus::kMaxIterations) {
    // the free set is the one at the returned point
    const Eigen::VectorXd grad = p.H * qp.solution() + p.g;
    for (int i = 0; i < 5; ++i) {
      const double x = qp.solution()(i);
      const bool clamped = (x == p.lower(i) && grad(i) > 0) || (x == p.upper(i) && grad(i) < 0);
      EXPECT_EQ(qp.is_free(i), !clamped);
    }
  }
}

TEST(BoxQPTest, RejectsWrongSizes) {
  BoxQP qp;
  qp.Allocate(2);
  const Eigen::Vector3d v3 = Eigen::Vector3d::Zero();
  const Eigen::Vector2d v2 = Eigen::Vector2d::Zero();
  EXPECT_THROW(qp.Solve(Eigen::Matrix2d::Identity(), v3, v2, v2, v2), std::invalid_argument);
  EXPECT_THROW(qp.Solve(Eigen::Matrix3d::Identity(), v2, v2, v2, v2), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
