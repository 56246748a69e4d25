// A calibration's decoding against the simulated encoders' hidden errors: the errors written as
// a calibration decode the true angles, and the nominal decoding reads what HiddenErrors says.
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/calibration/kinematic_calibration.h"
#include "dexmpc/world/simulated_phantom.h"
#include "../common/platform_arms.h"

namespace dexmpc {
namespace {

TEST(EncoderCalibrationFor, TheHiddenErrorsAsACalibrationDecodeTheTrueAngles) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int arm = 0; arm < static_cast<int>(testing::PlatformArms().size()); ++arm) {
    const HiddenErrors errors = RandomHiddenErrors(&rng, HiddenErrorBounds{});
    const ArmCalibration nominal = testing::PlatformCalibration(arm);
    const ArmCalibration truth = TrueCalibration(nominal, errors, PhantomJigPose());
    ArmKinematicCalibration found;
    found.jig = PhantomJigPose();
    for (int j = 0; j < 3; ++j) {
      found.encoder_offset[j] = errors.jig_error[j];
      found.ratio_scale[j] = 1 + errors.cable_ratio_error[j];
    }
    const ArmCalibration decoding = EncoderCalibrationFor(nominal, found);
    for (int trial = 0; trial < 50; ++trial) {
      const JointArray angles = {u(rng), 0.5 + u(rng), 1.5 + u(rng)};
      const CountArray counts = AnglesToCounts(angles, truth);
      const JointArray read = CountsToAngles(counts, decoding);
      const JointArray nominal_read = CountsToAngles(counts, nominal);
      for (int j = 0; j < 3; ++j) {
        const double count = 1 / decoding[j].CountsPerRadian();
        EXPECT_LE(std::abs(read[j] - angles[j]), 0.5 * count + 1e-9);  // the middle of the count
        // the nominal decoding reads jig + (p - jig - jig_error)(1 + ratio error)
        const double expected = PhantomJigPose()[j] + (angles[j] - PhantomJigPose()[j] - errors.jig_error[j]) *
                                                          (1 + errors.cable_ratio_error[j]);
        EXPECT_NEAR(nominal_read[j], expected, 1.01 / nominal[j].CountsPerRadian());
      }
    }
  }
}

}  // namespace
}  // namespace dexmpc
