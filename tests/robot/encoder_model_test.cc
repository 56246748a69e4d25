// Counts <-> angles with the nominal calibrations.
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/robot/encoder_model.h"

namespace dexmpc {
namespace {

TEST(EncoderModel, NominalResolution) {
  const ArmCalibration one = Premium10Calibration();
  const ArmCalibration one_five = Premium15Calibration();
  EXPECT_NEAR(one[0].CountsPerRadian(), 4096 * 10 / (2 * std::numbers::pi), 1e-9);
  EXPECT_NEAR(1 / one[1].CountsPerRadian(), 1.534e-4, 1e-7);
  EXPECT_NEAR(1 / one_five[0].CountsPerRadian(), 1.153e-4, 1e-7);
  EXPECT_NEAR(1 / one_five[2].CountsPerRadian(), 1.370e-4, 1e-7);
  EXPECT_DOUBLE_EQ(NominalCalibration(PhantomModel::kPremium15)[0].cable_ratio, 13.3);
  EXPECT_DOUBLE_EQ(NominalCalibration(PhantomModel::kPremium10)[0].cable_ratio, 10.0);
}

TEST(EncoderModel, FloorQuantizationAndOffset) {
  EncoderCalibration c;
  c.zero_counts = 250;
  const double per_count = 1 / c.CountsPerRadian();
  EXPECT_EQ(AngleToCounts(0.0, c), 250);
  EXPECT_EQ(AngleToCounts(0.99 * per_count, c), 250);
  EXPECT_EQ(AngleToCounts(1.01 * per_count, c), 251);
  EXPECT_EQ(AngleToCounts(-0.01 * per_count, c), 249);
  // a count reads as its middle
  EXPECT_DOUBLE_EQ(CountsToAngle(250, c), 0.5 * per_count);
  EXPECT_NEAR(CountsToAngle(260, c), 10.5 * per_count, 1e-15);
  EXPECT_EQ(AngleToCounts(std::nan(""), c), 0);
  EXPECT_EQ(AngleToCounts(1e300, c), std::numeric_limits<int32_t>::max());
}

TEST(EncoderModel, RoundTripWithinHalfACount) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const ArmCalibration c = Premium15Calibration();
  for (int trial = 0; trial < 1000; ++trial) {
    const JointArray angles = {u(rng), u(rng), u(rng)};
    const JointArray read = CountsToAngles(AnglesToCounts(angles, c), c);
    for (int j = 0; j < kArmJoints; ++j) {
      const double count = 1 / c[j].CountsPerRadian();
      EXPECT_LE(std::abs(read[j] - angles[j]), 0.5 * count + 1e-12);
    }
  }
}

}  // namespace
}  // namespace dexmpc
