// After start-up the estimator allocates nothing: encoder samples, mocap frames (with
// occlusions and spurious points) and estimates. Every operator new and malloc of this test
// binary is counted while the estimator runs (not while the test makes its synthetic data).
#include <gtest/gtest.h>

#include "dexmpc/estimation/state_estimator.h"
#include "synthetic_platform.h"

#include "../common/allocation_counter.h"

namespace dexmpc {
namespace {

using namespace testing_support;

TEST(StateEstimatorAllocation, RunsWithoutAllocating) {
  ModelPtr m = LoadModel(kTask);
  const Script script = LiftAndCircle(m.get());
  SyntheticMocapSettings mocap_settings;
  mocap_settings.occlusion_probability = 0.01;
  mocap_settings.spurious_rate = 0.5;
  SyntheticMocap mocap(m.get(), mocap_settings);
  mocap.Hide(2.0, 2.05, "object_marker");
  const Platform platform(m.get(), kTask);
  StateEstimator estimator(m.get(), platform);
  PlannerState estimate;
  estimate.Allocate(m.get());
  MocapFrame frame;
  frame.Reserve(64);
  long allocations = 0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = 0.001 * k;
    const bool counting = t >= 1.0;  // start-up: the first second
    const Truth truth = script(t);
    for (int arm = 0; arm < kArms; ++arm) {
      const EncoderSample sample = Encoders(truth, arm, t);
      const long n = CountAllocations([&] { estimator.AddEncoders(arm, sample); });
      if (counting) allocations += n;
    }
    mocap.Capture(t, script);
    while (mocap.Poll(t, &frame)) {
      const long n = CountAllocations([&] { estimator.AddMocapFrame(frame); });
      if (counting) allocations += n;
    }
    if (k % 10 == 0) {
      const long n = CountAllocations([&] { estimator.Estimate(t, &estimate); });
      if (counting) allocations += n;
    }
  }
  EXPECT_TRUE(estimator.status().ready);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace dexmpc
