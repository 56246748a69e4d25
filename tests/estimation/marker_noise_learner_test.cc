// The marker noise learnt from the object's fits: the first fit's noise at once, a plain mean of
// the first fits, clamped between the least and the largest noise, and nothing learnt with a
// time constant of 0.
#include "dexmpc/estimation/marker_noise_learner.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace dexmpc {
namespace {

// A fit of n markers whose residuals say the noise is `noise`: rms^2 n / (3 n - 6) = noise^2.
RigidFit FitOfNoise(double noise, int n) {
  RigidFit fit;
  fit.status = FitStatus::kOk;
  fit.rms_residual = noise * std::sqrt((3.0 * n - 6) / n);
  return fit;
}

TEST(MarkerNoiseLearner, TheFirstFitGivesItsNoiseAndTheNextAreAveraged) {
  MarkerNoiseLearner learner(0.0002, 0.25, 0.0015);
  EXPECT_DOUBLE_EQ(learner.noise(), 0.0002);
  ASSERT_TRUE(learner.Add(1.0, FitOfNoise(0.0006, 4), 4));
  EXPECT_NEAR(learner.noise(), 0.0006, 1e-12);
  // a second fit at the same time weighs as much as the first: the mean of the variances
  ASSERT_TRUE(learner.Add(1.0, FitOfNoise(0.0008, 5), 5));
  EXPECT_NEAR(learner.noise(), std::sqrt((0.0006 * 0.0006 + 0.0008 * 0.0008) / 2), 1e-12);
}

TEST(MarkerNoiseLearner, FollowsAChangeWithinAFewTimeConstants) {
  const double tau = 0.25;
  MarkerNoiseLearner learner(0.0001, tau, 0.0015);
  double t = 0;
  for (int k = 0; k < 240; ++k, t += 1.0 / 240) learner.Add(t, FitOfNoise(0.0003, 4), 4);
  EXPECT_NEAR(learner.noise(), 0.0003, 1e-9);
  for (int k = 0; k < 240 * 5 * tau; ++k, t += 1.0 / 240) learner.Add(t, FitOfNoise(0.0009, 4), 4);
  // after 5 time constants the variance is within exp(-5) of the new one
  EXPECT_NEAR(learner.noise() * learner.noise(), 0.0009 * 0.0009, 0.01 * 0.0009 * 0.0009);
}

TEST(MarkerNoiseLearner, ClampsToTheLeastAndTheLargestNoise) {
  MarkerNoiseLearner low(0.0005, 0.25, 0.0015);
  low.Add(0, FitOfNoise(0.0001, 4), 4);
  EXPECT_DOUBLE_EQ(low.noise(), 0.0005);
  MarkerNoiseLearner high(0.0005, 0.25, 0.0015);
  high.Add(0, FitOfNoise(0.01, 4), 4);
  EXPECT_DOUBLE_EQ(high.noise(), 0.0015);
  // a least noise above the largest stands
  MarkerNoiseLearner least_above(0.005, 0.25, 0.0015);
  least_above.Add(0, FitOfNoise(0.01, 4), 4);
  EXPECT_DOUBLE_EQ(least_above.noise(), 0.005);
}

TEST(MarkerNoiseLearner, LearnsNothingWithoutATimeConstant) {
  MarkerNoiseLearner learner(0.0002, 0, 0.0015);
  EXPECT_FALSE(learner.learning());
  EXPECT_FALSE(learner.Add(0, FitOfNoise(0.001, 4), 4));
  EXPECT_DOUBLE_EQ(learner.noise(), 0.0002);
}

TEST(MarkerNoiseLearner, RefusesBadSettings) {
  EXPECT_THROW(MarkerNoiseLearner(0.0002, NAN, 0.0015), std::invalid_argument);
  EXPECT_THROW(MarkerNoiseLearner(0.0002, 0.25, 0), std::invalid_argument);
  EXPECT_THROW(MarkerNoiseLearner(0.0002, 0.25, INFINITY), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
