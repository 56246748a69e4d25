// Latency calibration: the fingertip marker predicted from (quantized, offset) encoders against
// the same marker in the motion capture, delayed by 5, 11 and 20 ms; the log round trip; errors.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/calibration/latency_calibration.h"
#include "dexmpc/estimation/state_estimator.h"
#include "../estimation/synthetic_platform.h"

namespace dexmpc {
namespace {

using namespace testing_support;

// The object rests; arm 0 moves its tip briskly (0.3-2 Hz, incommensurate frequencies, so that
// the correlation has one clear peak; up to ~0.3 m/s); the other arms stand still.
Script WavingArm(const mjModel* m) {
  const Truth nominal = Nominal(m);
  return [nominal](double t) {
    Truth s = nominal;
    const double two_pi = 2 * std::numbers::pi;
    s.arms[0][0] += 0.25 * std::sin(two_pi * 0.37 * t) + 0.16 * std::sin(two_pi * 1.3 * t + 1);
    s.arms[0][1] += 0.15 * std::sin(two_pi * 0.53 * t + 2) + 0.10 * std::sin(two_pi * 1.7 * t);
    s.arms[0][2] += 0.20 * std::sin(two_pi * 0.29 * t + 0.5) + 0.10 * std::sin(two_pi * 2.1 * t + 3);
    return s;
  };
}

// Records `seconds` of arm 0's encoders (with a hidden zero error of 40 counts per joint: a
// constant offset of the predicted tip) and of the mocap (delayed by `latency`), through the
// estimator when with_estimator (its point owners leave the object and bases out).
LatencyLog Record(const mjModel* m, double latency, double seconds, bool with_estimator,
                  LatencyLogTime time_kind = LatencyLogTime::kArrival) {
  const Script script = WavingArm(m);
  SyntheticMocapSettings s;
  s.latency = latency;
  s.include_tip_marker = true;
  s.tip_arm = 0;
  s.seed = static_cast<uint32_t>(1000 * latency) + 5;
  SyntheticMocap mocap(m, s);
  const Platform platform(m, kTask);
  StateEstimator estimator(m, platform);
  LatencyLogRecorder recorder(m, platform, 0, time_kind);
  recorder.Reserve(seconds);
  MocapFrame frame;
  for (int k = 0; k <= static_cast<int>(std::lround(seconds * 1000)); ++k) {
    const double t = 0.001 * k;
    const Truth truth = script(t);
    EncoderSample sample = Encoders(truth, 0, t);
    for (auto& c : sample.counts) c += 40;
    EXPECT_TRUE(recorder.AddEncoders(sample));
    mocap.Capture(t, script);
    while (mocap.Poll(t, &frame)) {
      if (with_estimator) {
        estimator.AddMocapFrame(frame);
        recorder.SetBasePose(estimator.base(0).position(), estimator.base(0).orientation());
        EXPECT_TRUE(recorder.AddMocapFrame(frame, estimator.point_owner()));
      } else {
        EXPECT_TRUE(recorder.AddMocapFrame(frame));
      }
    }
  }
  return recorder.log();
}

class LatencyCalibrationTest : public ::testing::TestWithParam<double> {};

TEST_P(LatencyCalibrationTest, FindsTheMocapDelay) {
  const ModelPtr m = LoadModel(kTask);
  const double latency = GetParam();
  const LatencyLog log = Record(m.get(), latency, 60.0, /*with_estimator=*/true);  // a one-minute log
  const LatencyCalibration result = CalibrateLatency(log);
  std::printf("delay %.1f ms: estimated %.2f ms (correlation %.4f, %d of %d frames with a tip)\n", 1e3 * latency,
              1e3 * result.estimate.delay, result.estimate.peak_correlation, result.num_matched, result.num_frames);
  ASSERT_TRUE(result.estimate.ok()) << LatencyStatusName(result.estimate.status);
  EXPECT_NEAR(result.estimate.delay, latency, 0.001);
  EXPECT_GT(result.num_matched, 0.95 * result.num_frames);  // the tip was found in nearly every frame
}

INSTANTIATE_TEST_SUITE_P(Delays, LatencyCalibrationTest, ::testing::Values(0.005, 0.011, 0.020));

TEST(LatencyCalibration, PicksTheTipAmongAllPoints) {
  // without the estimator's labels every point of a frame is a candidate: the nearest to the
  // predicted tip is still the tip marker.
  const ModelPtr m = LoadModel(kTask);
  const LatencyLog log = Record(m.get(), 0.011, 6.0, /*with_estimator=*/false);
  int frames = 0;
  for (size_t i = 0; i < log.mocap_time.size(); ++i) frames += i == 0 || log.mocap_time[i] != log.mocap_time[i - 1];
  EXPECT_GT(log.mocap_point.size(), 15u * frames);  // all markers were logged
  const LatencyCalibration result = CalibrateLatency(log);
  ASSERT_TRUE(result.estimate.ok()) << LatencyStatusName(result.estimate.status);
  EXPECT_NEAR(result.estimate.delay, 0.011, 0.001);
}

TEST(LatencyCalibration, CaptureTimesShowNoDelay) {
  // logged with the tracker's capture times (true ones here) the mocap does not lag.
  const ModelPtr m = LoadModel(kTask);
  const LatencyLog log = Record(m.get(), 0.011, 6.0, true, LatencyLogTime::kCapture);
  LatencyCalibrationSettings calibration;
  calibration.latency.min_lag = -0.02;
  const LatencyCalibration result = CalibrateLatency(log, calibration);
  ASSERT_TRUE(result.estimate.ok()) << LatencyStatusName(result.estimate.status);
  EXPECT_NEAR(result.estimate.delay, 0.0, 0.001);
}

TEST(LatencyCalibration, PredictorMatchesTheKinematics) {
  const ModelPtr m = LoadModel(kTask);
  const Platform platform(m.get(), kTask);
  TipMarkerPredictor predictor(m.get(), platform, 2);
  SyntheticMocap mocap(m.get(), SyntheticMocapSettings{});
  Truth truth = Nominal(m.get());
  truth.arms[2] = {0.3, 0.6, 1.9};
  truth.base_pos[2] += Eigen::Vector3d(0.01, 0.02, 0);
  truth.base_quat[2] = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) * truth.base_quat[2];
  mocap.Pose(truth);
  const Eigen::Vector3d expected = mocap.SitePos("arm2_tip_marker");
  EXPECT_LT((predictor.Predict(truth.arms[2], truth.base_pos[2], truth.base_quat[2]) - expected).norm(), 1e-12);
  EXPECT_THROW(TipMarkerPredictor(m.get(), platform, 7), InputError);
  EXPECT_THROW(TipMarkerPredictor(m.get(), platform, 0, "no_site"), InputError);
}

TEST(LatencyCalibration, LogRoundTrip) {
  const ModelPtr m = LoadModel(kTask);
  const LatencyLog log = Record(m.get(), 0.011, 3.0, true);
  const std::string path = ::testing::TempDir() + "/latency_log.csv";
  WriteLatencyLog(path, log);
  const LatencyLog read = ReadLatencyLog(path);
  EXPECT_EQ(read.time_kind, LatencyLogTime::kArrival);
  ASSERT_EQ(read.tip_time.size(), log.tip_time.size());
  ASSERT_EQ(read.mocap_time.size(), log.mocap_time.size());
  for (size_t i = 0; i < log.tip.size(); ++i) {
    EXPECT_NEAR(read.tip_time[i], log.tip_time[i], 1e-9 + 1e-12);
    EXPECT_LT((read.tip[i] - log.tip[i]).norm(), 1e-8);
  }
  for (size_t i = 0; i < log.mocap_point.size(); ++i) {
    EXPECT_NEAR(read.mocap_time[i], log.mocap_time[i], 1e-9 + 1e-12);
    EXPECT_LT((read.mocap_point[i] - log.mocap_point[i]).norm(), 1e-8);
  }
  LatencyCalibrationSettings s;
  s.latency.min_overlap = 0.5;
  EXPECT_NEAR(CalibrateLatency(read, s).estimate.delay, CalibrateLatency(log, s).estimate.delay, 1e-6);
}

TEST(LatencyCalibration, BadLogsNameTheLine) {
  const std::string path = ::testing::TempDir() + "/bad_latency_log.csv";
  const auto expect_error = [&](const std::string& text, const std::string& where) {
    std::ofstream(path) << text;
    try {
      ReadLatencyLog(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.element(), where) << e.what();
      EXPECT_EQ(e.file(), path);
    }
  };
  const std::string header = "time,tip_x,tip_y,tip_z,marker_x,marker_y,marker_z\n";
  expect_error("time,x,y,z\n", "line 1");
  expect_error(header + "0.1,1,2,3,nan,nan,nan\n0.2,1,2,x,nan,nan,nan\n", "line 3");
  expect_error(header + "0.1,1,2,3,4,5,6\n", "line 2");                      // both triples
  expect_error(header + "0.1,nan,nan,nan,nan,nan,nan\n", "line 2");          // neither
  expect_error(header + "0.1,1,2,3,nan,nan\n", "line 2");                    // 6 columns
  expect_error(header + "0.2,1,2,3,nan,nan,nan\n0.1,1,2,3,nan,nan,nan\n", "line 3");  // time back
  expect_error(header + "nan,1,2,3,nan,nan,nan\n", "line 2");
  EXPECT_THROW(ReadLatencyLog(::testing::TempDir() + "/no_such_log.csv"), InputError);
}

TEST(LatencyCalibration, FailsClearlyWithoutASignal) {
  const ModelPtr m = LoadModel(kTask);
  const Platform platform(m.get(), kTask);
  LatencyLog empty;
  EXPECT_FALSE(CalibrateLatency(empty).estimate.ok());
  // a still arm: nothing to correlate
  LatencyLogRecorder recorder(m.get(), platform, 0);
  const Truth still = Nominal(m.get());
  TipMarkerPredictor predictor(m.get(), platform, 0);
  const Eigen::Vector3d tip = predictor.Predict(still.arms[0]);
  for (int k = 0; k < 3000; ++k) {
    recorder.AddEncoders(Encoders(still, 0, 0.001 * k));
    if (k % 4 == 0) {
      MocapFrame frame;
      frame.arrival_time = frame.capture_time = 0.001 * k + 0.011;
      frame.points = {tip};
      recorder.AddMocapFrame(frame);
    }
  }
  const LatencyCalibration result = CalibrateLatency(recorder.log());
  EXPECT_FALSE(result.estimate.ok());
  EXPECT_GT(result.num_matched, 700);
}

}  // namespace
}  // namespace dexmpc
