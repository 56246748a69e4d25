#include "dexmpc/calibration/latency.h"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>

namespace dexmpc {
namespace {

constexpr double kNoise = 0.0003;  // mocap noise, 0.3 mm

// A smooth random-ish 3-D motion: per axis, a sum of 8 sinusoids of 0.2 to 3 Hz
// and 2 to 15 mm amplitude with random phases.
class Motion {
 public:
  explicit Motion(std::mt19937& rng) {
    std::uniform_real_distribution<double> frequency(0.2, 3.0);
    std::uniform_real_distribution<double> amplitude(0.002, 0.015);
    std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
    for (auto& axis : waves_) {
      for (Wave& wave : axis) {
        wave = {2.0 * std::numbers::pi * frequency(rng), amplitude(rng), phase(rng)};
      }
    }
  }

  Eigen::Vector3d At(double t) const {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int axis = 0; axis < 3; ++axis) {
      for (const Wave& wave : waves_[axis]) {
        x(axis) += wave.amplitude * std::sin(wave.omega * t + wave.phase);
      }
    }
    return x;
  }

 private:
  struct Wave {
    double omega, amplitude, phase;
  };
  std::array<std::array<Wave, 8>, 3> waves_;
};

// A recording: times and one column per sample.
struct Recording {
  Eigen::VectorXd times;
  Eigen::Matrix3Xd values;
};

// Samples motion(t - delay) + offset + noise at rate from start to end.
Recording Record(std::mt19937& rng, const Motion& motion, double rate, double start, double end,
                 double delay, const Eigen::Vector3d& offset, double noise) {
  std::normal_distribution<double> gaussian(0.0, 1.0);
  const int n = static_cast<int>(std::floor((end - start) * rate)) + 1;
  Recording recording{Eigen::VectorXd(n), Eigen::Matrix3Xd(3, n)};
  for (int i = 0; i < n; ++i) {
    const double t = start + i / rate;
    recording.times(i) = t;
    recording.values.col(i) = motion.At(t - delay) + offset +
                              noise * Eigen::Vector3d(gaussian(rng), gaussian(rng), gaussian(rng));
  }
  return recording;
}

// The project's case: A from the encoders at 1 kHz, B from mocap at 240 Hz,
// starting at an unaligned time, in another frame (offset) and with noise.
struct Pair {
  Recording a, b;
};
Pair EncoderAndMocap(std::mt19937& rng, double delay, double duration = 60.0) {
  const Motion motion(rng);
  std::uniform_real_distribution<double> phase(0.0, 1.0 / 240.0);
  Pair pair;
  pair.a = Record(rng, motion, 1000.0, 0.0, duration, 0.0, Eigen::Vector3d::Zero(), 0.00001);
  pair.b = Record(rng, motion, 240.0, phase(rng), duration, delay, Eigen::Vector3d(0.35, -0.2, 0.9),
                  kNoise);
  return pair;
}

LatencyEstimate Estimate(const Pair& pair, const LatencySettings& settings = {}) {
  return EstimateLatency(pair.a.times, pair.a.values, pair.b.times, pair.b.values, settings);
}

TEST(EstimateLatencyTest, FindsTheMocapDelayWithinAMillisecond) {
  std::mt19937 rng(31);
  for (const double delay : {0.005, 0.011, 0.020}) {
    for (int trial = 0; trial < 2; ++trial) {
      const LatencyEstimate estimate = Estimate(EncoderAndMocap(rng, delay));
      ASSERT_TRUE(estimate.ok()) << LatencyStatusName(estimate.status);
      EXPECT_NEAR(estimate.delay, delay, 0.001) << "trial " << trial;
      EXPECT_GT(estimate.peak_correlation, 0.5);
      EXPECT_LE(estimate.peak_correlation, 1.0);
      EXPECT_GT(estimate.num_samples, 50000);
    }
  }
}

TEST(EstimateLatencyTest, BothDetrendModesWork) {
  std::mt19937 rng(32);
  const Pair pair = EncoderAndMocap(rng, 0.011);
  for (const Detrend detrend : {Detrend::kRemoveMean, Detrend::kFirstDifference}) {
    LatencySettings settings;
    settings.detrend = detrend;
    const LatencyEstimate estimate = Estimate(pair, settings);
    ASSERT_TRUE(estimate.ok()) << LatencyStatusName(estimate.status);
    EXPECT_NEAR(estimate.delay, 0.011, 0.001);
  }
}

// Between grid points the parabola must interpolate: a delay of 11.5 ms is
// found to a fraction of the 1 ms step, without noise.
TEST(EstimateLatencyTest, RefinesBetweenGridSteps) {
  std::mt19937 rng(33);
  const Motion motion(rng);
  const Recording a = Record(rng, motion, 1000.0, 0.0, 30.0, 0.0, Eigen::Vector3d::Zero(), 0.0);
  const Recording b = Record(rng, motion, 1000.0, 0.0, 30.0, 0.0115, Eigen::Vector3d::Zero(), 0.0);
  const LatencyEstimate estimate = EstimateLatency(a.times, a.values, b.times, b.values);
  ASSERT_TRUE(estimate.ok());
  EXPECT_NEAR(estimate.delay, 0.0115, 0.0002);
  EXPECT_GT(estimate.peak_correlation, 0.99);
}

TEST(EstimateLatencyTest, ScalarSignalsAndNegativeLags) {
  std::mt19937 rng(34);
  const Pair pair = EncoderAndMocap(rng, 0.011);
  const Eigen::VectorXd a = pair.a.values.row(1).transpose();
  const Eigen::VectorXd b = pair.b.values.row(1).transpose();
  const LatencyEstimate scalar = EstimateScalarLatency(pair.a.times, a, pair.b.times, b);
  ASSERT_TRUE(scalar.ok()) << LatencyStatusName(scalar.status);
  EXPECT_NEAR(scalar.delay, 0.011, 0.0015);

  // swapped, B leads A by 11 ms: a lag of -11 ms in a range that allows it.
  LatencySettings settings;
  settings.min_lag = -0.05;
  settings.max_lag = 0.05;
  const LatencyEstimate swapped =
      EstimateLatency(pair.b.times, pair.b.values, pair.a.times, pair.a.values, settings);
  ASSERT_TRUE(swapped.ok()) << LatencyStatusName(swapped.status);
  EXPECT_NEAR(swapped.delay, -0.011, 0.001);
}

TEST(EstimateLatencyTest, DelayOutsideTheLagRangeIsReported) {
  std::mt19937 rng(35);
  const Pair pair = EncoderAndMocap(rng, 0.15);
  const LatencyEstimate estimate = Estimate(pair);
  EXPECT_EQ(estimate.status, LatencyStatus::kPeakAtLagLimit);
  EXPECT_FALSE(estimate.ok());
  EXPECT_DOUBLE_EQ(estimate.delay, 0.1);

  LatencySettings wider;
  wider.max_lag = 0.2;
  const LatencyEstimate widened = Estimate(pair, wider);
  ASSERT_TRUE(widened.ok());
  EXPECT_NEAR(widened.delay, 0.15, 0.001);
}

TEST(EstimateLatencyTest, ZeroDelayAtTheLowerLimitIsFound) {
  std::mt19937 rng(36);
  const LatencyEstimate estimate = Estimate(EncoderAndMocap(rng, 0.0));
  ASSERT_TRUE(estimate.ok()) << LatencyStatusName(estimate.status);
  EXPECT_NEAR(estimate.delay, 0.0, 0.001);
}

TEST(EstimateLatencyTest, TooShortSignalsAreReported) {
  std::mt19937 rng(37);
  const Pair half_second = EncoderAndMocap(rng, 0.011, 0.5);
  EXPECT_EQ(Estimate(half_second).status, LatencyStatus::kTooShort);

  const Eigen::VectorXd one_time = Eigen::VectorXd::Zero(1);
  const Eigen::Matrix3Xd one_value = Eigen::Matrix3Xd::Zero(3, 1);
  const Pair pair = EncoderAndMocap(rng, 0.011, 5.0);
  EXPECT_EQ(EstimateLatency(one_time, one_value, pair.b.times, pair.b.values).status,
            LatencyStatus::kTooShort);
  EXPECT_EQ(EstimateLatency(pair.a.times, pair.a.values, Eigen::VectorXd(0), Eigen::Matrix3Xd(3, 0))
                .status,
            LatencyStatus::kTooShort);

  // recordings of different stretches of time that hardly overlap.
  Pair apart = EncoderAndMocap(rng, 0.011, 5.0);
  apart.b.times.array() += 4.5;
  EXPECT_EQ(Estimate(apart).status, LatencyStatus::kTooShort);
}

TEST(EstimateLatencyTest, FlatAndUnrelatedSignalsAreReported) {
  std::mt19937 rng(38);
  const Pair pair = EncoderAndMocap(rng, 0.011, 10.0);

  Eigen::Matrix3Xd constant = pair.b.values;
  constant.colwise() = Eigen::Vector3d(0.35, -0.2, 0.9);
  for (const Detrend detrend : {Detrend::kRemoveMean, Detrend::kFirstDifference}) {
    LatencySettings settings;
    settings.detrend = detrend;
    const LatencyEstimate flat_b =
        EstimateLatency(pair.a.times, pair.a.values, pair.b.times, constant, settings);
    EXPECT_EQ(flat_b.status, LatencyStatus::kFlatSignal);
    EXPECT_FALSE(flat_b.ok());
    const LatencyEstimate flat_a =
        EstimateLatency(pair.a.times, Eigen::Matrix3Xd::Constant(3, pair.a.times.size(), 0.1),
                        pair.b.times, pair.b.values, settings);
    EXPECT_EQ(flat_a.status, LatencyStatus::kFlatSignal);
  }

  // noise against motion correlates weakly.
  Eigen::Matrix3Xd noise(3, pair.b.times.size());
  std::normal_distribution<double> gaussian(0.0, kNoise);
  for (Eigen::Index i = 0; i < noise.size(); ++i) noise.data()[i] = gaussian(rng);
  const LatencyEstimate unrelated =
      EstimateLatency(pair.a.times, pair.a.values, pair.b.times, noise);
  EXPECT_EQ(unrelated.status, LatencyStatus::kWeakCorrelation);
  EXPECT_LT(unrelated.peak_correlation, 0.2);
}

TEST(EstimateLatencyTest, InvalidInputIsReported) {
  std::mt19937 rng(39);
  const Pair pair = EncoderAndMocap(rng, 0.011, 5.0);
  const auto status = [&](const Eigen::VectorXd& ta, const Eigen::MatrixXd& a,
                          const Eigen::VectorXd& tb, const Eigen::MatrixXd& b,
                          const LatencySettings& settings = {}) {
    return EstimateLatency(ta, a, tb, b, settings).status;
  };
  EXPECT_EQ(status(pair.a.times, pair.a.values, pair.b.times, pair.b.values), LatencyStatus::kOk);

  Eigen::VectorXd unsorted = pair.b.times;
  std::swap(unsorted(10), unsorted(11));
  EXPECT_EQ(status(pair.a.times, pair.a.values, unsorted, pair.b.values),
            LatencyStatus::kInvalidInput);
  Eigen::VectorXd repeated = pair.b.times;
  repeated(11) = repeated(10);
  EXPECT_EQ(status(pair.a.times, pair.a.values, repeated, pair.b.values),
            LatencyStatus::kInvalidInput);
  Eigen::Matrix3Xd with_nan = pair.b.values;
  with_nan(2, 7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(status(pair.a.times, pair.a.values, pair.b.times, with_nan),
            LatencyStatus::kInvalidInput);
  EXPECT_EQ(status(pair.a.times, pair.a.values.topRows(2), pair.b.times, pair.b.values),
            LatencyStatus::kInvalidInput);
  EXPECT_EQ(status(pair.a.times.head(10), pair.a.values, pair.b.times, pair.b.values),
            LatencyStatus::kInvalidInput);

  LatencySettings settings;
  settings.grid_step = 0.0;
  EXPECT_EQ(status(pair.a.times, pair.a.values, pair.b.times, pair.b.values, settings),
            LatencyStatus::kInvalidInput);
  settings = LatencySettings();
  settings.max_lag = -0.01;
  EXPECT_EQ(status(pair.a.times, pair.a.values, pair.b.times, pair.b.values, settings),
            LatencyStatus::kInvalidInput);
  settings = LatencySettings();
  settings.grid_step = 1e-12;  // a grid too fine to allocate
  EXPECT_EQ(status(pair.a.times, pair.a.values, pair.b.times, pair.b.values, settings),
            LatencyStatus::kInvalidInput);
}

TEST(EstimateLatencyTest, StatusNamesAreDistinct) {
  std::set<std::string> names;
  for (const LatencyStatus status :
       {LatencyStatus::kOk, LatencyStatus::kInvalidInput, LatencyStatus::kTooShort,
        LatencyStatus::kFlatSignal, LatencyStatus::kPeakAtLagLimit,
        LatencyStatus::kWeakCorrelation}) {
    names.insert(std::string(LatencyStatusName(status)));
  }
  EXPECT_EQ(names.size(), 6u);
}

}  // namespace
}  // namespace dexmpc
