// The PD controller and the estimator share one encoder decoding (robot/encoder_filter.h): the
// same counts give them the same angles.
#include <gtest/gtest.h>

#include "dexmpc/estimation/arm_state_filter.h"
#include "dexmpc/robot/pd_controller.h"

namespace dexmpc {
namespace {

EncoderSample Sample(double t, int yaw, int thigh = 0, int shin = 0) { return {t, {yaw, thigh, shin}}; }

TEST(EncoderDecoding, ThePdControllerAndTheEstimatorReadTheSameAngle) {
  PdController pd;
  ArmStateFilter estimator(pd.settings().calibration);
  for (int k = 0; k < 20; ++k) {
    const EncoderSample s = Sample(0.001 * k, 37 * k - 5, -11 * k, 3 * k + 1);
    pd.Update(s, JointTarget{});
    estimator.Add(s);
    for (int j = 0; j < 3; ++j) ASSERT_EQ(pd.angles()[j], estimator.phantom_positions()[j]) << k << " " << j;
  }
}

}  // namespace
}  // namespace dexmpc
