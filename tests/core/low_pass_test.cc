// The low-pass gain (core/low_pass.h): exact over any step, and its two forms agree.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dexmpc/core/low_pass.h"

namespace dexmpc {
namespace {

// Ten steps of 1 ms leave the same fraction of a step input as one step of 10 ms.
TEST(LowPassGain, StepsOfAnyLengthAgree) {
  const double f = 7.0;
  double x = 0;
  for (int k = 0; k < 10; ++k) x += LowPassGain(f, 0.001) * (1.0 - x);
  EXPECT_NEAR(x, LowPassGain(f, 0.01), 1e-14);
}

// After one time constant a step input is 1 - 1/e of the way; no time, no move.
TEST(LowPassGain, OneTimeConstantGoesOneMinusOneOverEOfTheWay) {
  const double f = 3.0, tau = 1 / (2 * std::numbers::pi * f);
  EXPECT_NEAR(LowPassGain(f, tau), 1 - std::exp(-1.0), 1e-15);
  EXPECT_NEAR(LowPassGainOfTimeConstant(tau, tau), 1 - std::exp(-1.0), 1e-15);
  EXPECT_NEAR(LowPassGainOfTimeConstant(tau, 0.004), LowPassGain(f, 0.004), 1e-15);
  EXPECT_EQ(LowPassGain(f, 0.0), 0.0);
  EXPECT_EQ(LowPassGain(0.0, 0.01), 0.0);
}

}  // namespace
}  // namespace dexmpc
