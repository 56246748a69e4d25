// The calibrations and the run-time filter read encoder counts with one decoding, the middle of
// the count (robot/encoder_model.h): the kinematic fit models a calibrated angle as
// jig + offset + (nominal reading - jig) / ratio_scale, and the decoding it writes
// (EncoderCalibrationFor) must give the filter exactly that angle from the same counts. A filter
// reading another point of the count than the fit's reading differs by up to a count.
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/calibration/kinematic_calibration.h"
#include "dexmpc/robot/encoder_filter.h"

namespace dexmpc {
namespace {

TEST(EncoderDecoding, TheFilterReadsWhatTheCalibrationFittedFromTheSameCounts) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-0.6, 0.6), offset(-0.05, 0.05), scale(-0.03, 0.03);
  for (const PhantomModel model : {PhantomModel::kPremium10, PhantomModel::kPremium15}) {
    const ArmCalibration nominal = NominalCalibration(model);
    for (int arm = 0; arm < 4; ++arm) {
      ArmKinematicCalibration found;
      found.jig = PhantomJigPose();
      for (int j = 0; j < kArmJoints; ++j) found.encoder_offset[j] = offset(rng), found.ratio_scale[j] = 1 + scale(rng);
      EncoderFilter filter(EncoderCalibrationFor(nominal, found));
      for (int k = 0; k < 50; ++k) {
        const JointArray truth = {angle(rng), 0.4 + angle(rng), 1.6 + angle(rng)};
        const CountArray counts = AnglesToCounts(truth, nominal);
        ASSERT_EQ(filter.Add({0.001 * k, counts}), InputStatus::kAccepted);
        const JointArray read = CountsToAngles(counts, nominal);  // what the fit reads
        for (int j = 0; j < kArmJoints; ++j) {
          const double fitted = found.jig[j] + found.encoder_offset[j] + (read[j] - found.jig[j]) / found.ratio_scale[j];
          // a hundredth of a count: rounding only (a count is 1.2e-4 to 1.5e-4 rad)
          EXPECT_NEAR(filter.angles()[j], fitted, 0.01 / nominal[j].CountsPerRadian())
              << "arm " << arm << " joint " << j << " sample " << k;
        }
      }
    }
  }
}

// The decoding is unbiased: over angles spread across many counts its mean error is near zero
// (reading the count's edge would be half a count low) and each error is within half a count.
TEST(EncoderDecoding, TheMiddleOfTheCountIsUnbiased) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  const ArmCalibration c = Premium15Calibration();
  for (int j = 0; j < kArmJoints; ++j) {
    const double count = 1 / c[j].CountsPerRadian();
    double sum = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const double truth = angle(rng);
      const double error = CountsToAngle(AngleToCounts(truth, c[j]), c[j]) - truth;
      ASSERT_LE(std::abs(error), 0.5 * count * (1 + 1e-9)) << "joint " << j << " angle " << truth;
      sum += error;
    }
    // uniform within a count: the mean's standard error is count / sqrt(12 n) = 0.002 count
    EXPECT_LT(std::abs(sum / n), 0.01 * count) << "joint " << j;
  }
}

}  // namespace
}  // namespace dexmpc
