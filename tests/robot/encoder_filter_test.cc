// The one encoder decoding: angles at the middle of their count, velocities by an exact
// first-order low-pass of the finite differences (step, ramp), and the samples it refuses.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dexmpc/robot/encoder_filter.h"

namespace dexmpc {
namespace {

const ArmCalibration kCalibration = Premium10Calibration();
const double kCountsPerRadian = kCalibration[0].CountsPerRadian();

EncoderSample Sample(double t, int yaw, int thigh = 0, int shin = 0) { return {t, {yaw, thigh, shin}}; }

TEST(EncoderFilter, AnAngleIsTheMiddleOfItsCount) {
  EncoderFilter f(kCalibration);
  EXPECT_FALSE(f.has_sample());
  ASSERT_EQ(f.Add(Sample(0.0, 100, -7, 0)), InputStatus::kAccepted);
  EXPECT_DOUBLE_EQ(f.angles()[0], 100.5 / kCountsPerRadian);
  EXPECT_DOUBLE_EQ(f.angles()[1], -6.5 / kCountsPerRadian);
  EXPECT_DOUBLE_EQ(f.velocities()[0], 0.0);  // one sample: no velocity yet
}

TEST(EncoderFilter, AStepDecaysAtTheCutoffAndARampIsFollowed) {
  const double f_c = 20, dt = 0.001;
  EncoderFilter step(kCalibration, {.velocity_cutoff_hz = f_c});
  step.Add(Sample(0.0, 0));
  step.Add(Sample(dt, 0));  // v starts at the first difference: 0
  // a velocity step: 10 counts per sample from here on; v approaches it as 1 - exp(-2π f_c t)
  const double rate = 10 / kCountsPerRadian / dt;
  for (int k = 2; k <= 50; ++k) {
    step.Add(Sample(k * dt, 10 * (k - 1)));
    const double expected = rate * (1 - std::exp(-2 * std::numbers::pi * f_c * (k - 1) * dt));
    ASSERT_NEAR(step.velocities()[0], expected, 1e-9 * rate) << k;
  }
  // no cutoff: the raw difference
  EncoderFilter raw(kCalibration, {.velocity_cutoff_hz = 0});
  raw.Add(Sample(0.0, 0));
  raw.Add(Sample(dt, 3));
  EXPECT_DOUBLE_EQ(raw.velocities()[0], 3 / kCountsPerRadian / dt);
}

TEST(EncoderFilter, AGapRestartsTheVelocityAndBadSamplesAreRefused) {
  EncoderFilter f(kCalibration, {.velocity_cutoff_hz = 5, .max_sample_gap = 0.05});
  f.Add(Sample(0.0, 0));
  f.Add(Sample(0.001, 0));
  f.Add(Sample(0.101, 100));  // after 100 ms: the difference over the gap, unfiltered
  EXPECT_DOUBLE_EQ(f.velocities()[0], 100 / kCountsPerRadian / 0.1);
  const JointArray before = f.angles();
  EXPECT_EQ(f.Add(Sample(0.101, 5)), InputStatus::kDuplicate);
  EXPECT_EQ(f.Add(Sample(0.05, 5)), InputStatus::kOutOfOrder);
  EXPECT_EQ(f.Add(Sample(NAN, 5)), InputStatus::kNonFinite);
  EXPECT_EQ(f.angles(), before);
  f.Reset();
  EXPECT_FALSE(f.has_sample());
  EXPECT_THROW(EncoderFilter(kCalibration, {.velocity_cutoff_hz = NAN}), std::invalid_argument);
  EXPECT_THROW(EncoderFilter(kCalibration, {.max_sample_gap = 0}), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
