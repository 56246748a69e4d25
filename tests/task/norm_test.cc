// Every norm's value, gradient and Hessian against its formula and finite differences.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/task/norm.h"

namespace dexmpc {
namespace {

constexpr NormType kNorms[] = {NormType::kQuadratic, NormType::kSmoothL2, NormType::kSmoothAbs,
                               NormType::kSmoothAngle};

TEST(Norm, ValuesFollowTheirFormulas) {
  const double r[3] = {0.3, -0.4, 1.2};
  const double p = 0.1;
  EXPECT_DOUBLE_EQ(EvaluateNorm(NormType::kQuadratic, p, r, 3, nullptr, nullptr), 0.09 + 0.16 + 1.44);
  EXPECT_DOUBLE_EQ(EvaluateNorm(NormType::kSmoothL2, p, r, 3, nullptr, nullptr),
                   std::sqrt(0.09 + 0.16 + 1.44 + 0.01) - 0.1);
  EXPECT_DOUBLE_EQ(EvaluateNorm(NormType::kSmoothAbs, p, r, 3, nullptr, nullptr),
                   std::sqrt(0.09 + 0.01) + std::sqrt(0.16 + 0.01) + std::sqrt(1.44 + 0.01) - 0.3);
  EXPECT_DOUBLE_EQ(EvaluateNorm(NormType::kSmoothAngle, p, r, 3, nullptr, nullptr),
                   std::atan2(std::sqrt(0.09 + 0.16 + 0.01) - 0.1, 1.2));
  // the angle of a vector tilted by 30 degrees, to first order in p
  const double tilted[3] = {std::sin(std::numbers::pi / 6), 0, std::cos(std::numbers::pi / 6)};
  EXPECT_NEAR(EvaluateNorm(NormType::kSmoothAngle, 1e-9, tilted, 3, nullptr, nullptr), std::numbers::pi / 6, 1e-8);
  // in the plane: (sin a, cos a) is the angle a, whichever its sign, up to a half turn
  for (const double a : {0.4, -0.4, 2.9, -2.9}) {
    const double planar[2] = {std::sin(a), std::cos(a)};
    EXPECT_NEAR(EvaluateNorm(NormType::kSmoothAngle, 1e-9, planar, 2, nullptr, nullptr), std::abs(a), 1e-8) << a;
  }
}

TEST(Norm, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0, 1);
  for (NormType type : kNorms) {
    for (int trial = 0; trial < 50; ++trial) {
      const int n = type == NormType::kSmoothAngle ? 2 + trial % 2 : 1 + trial % 5;
      std::vector<double> r(n);
      for (double& v : r) v = normal(rng);
      const double p = 0.05 + 0.5 * std::abs(normal(rng));
      std::vector<double> g(n), h(n * n);
      EvaluateNorm(type, p, r.data(), n, g.data(), h.data());
      const double eps = 1e-6;
      for (int i = 0; i < n; ++i) {
        std::vector<double> plus = r, minus = r;
        plus[i] += eps;
        minus[i] -= eps;
        const double fd = (EvaluateNorm(type, p, plus.data(), n, nullptr, nullptr) -
                           EvaluateNorm(type, p, minus.data(), n, nullptr, nullptr)) / (2 * eps);
        EXPECT_NEAR(g[i], fd, 1e-6) << NormName(type) << " gradient " << i;
        std::vector<double> gp(n), gm(n);
        EvaluateNorm(type, p, plus.data(), n, gp.data(), nullptr);
        EvaluateNorm(type, p, minus.data(), n, gm.data(), nullptr);
        for (int j = 0; j < n; ++j) {
          EXPECT_NEAR(h[j * n + i], (gp[j] - gm[j]) / (2 * eps), 1e-5) << NormName(type) << " hessian " << j << "," << i;
        }
      }
    }
  }
}

TEST(Norm, ParsesItsNames) {
  for (NormType type : kNorms) EXPECT_EQ(ParseNorm(NormName(type)), type);
  EXPECT_FALSE(ParseNorm("l1").has_value());
}

}  // namespace
}  // namespace dexmpc
