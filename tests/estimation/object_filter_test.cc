// The estimator's filters on their own: the Procrustes pose covariance against Monte Carlo, the
// object's Kalman filter (constant velocity, gating, restarts, hold), the bases' averaging and
// move detection, the arms' encoder decoding and velocity filter.
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/estimation/arm_state_filter.h"
#include "dexmpc/estimation/base_filter.h"
#include "dexmpc/estimation/object_filter.h"
#include "dexmpc/estimation/procrustes.h"
#include "dexmpc/estimation/rotation.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

// A hard lid layout, object frame: the model's first one (before the markers were spread), four
// markers within 4.3 mm of a line, so one tilt axis is measured to ~5 degrees per frame. The
// filter is tested on it because it is the worst case a user's object may give.
Eigen::Matrix3Xd LidMarkers() {
  Eigen::Matrix3Xd p(3, 4);
  p << 0.018, 0.003, 0.015, -0.010,  //
      0.024, -0.013, 0.015, -0.028,  //
      0.063, 0.063, 0.063, 0.063;
  return p;
}

TEST(FitCovariance, MatchesMonteCarlo) {
  const double sigma = 0.0003;
  const Eigen::Matrix3Xd body = LidMarkers();
  for (const int num_markers : {4, 3}) {
    // three: markers 0, 1, 3 (0, 1, 2 lie within 0.6 mm of a line: a tilt std of ~35 degrees,
    // far outside any small-noise model)
    Eigen::Matrix3Xd layout = body;
    if (num_markers == 3) layout = (Eigen::Matrix3Xd(3, 3) << body.col(0), body.col(1), body.col(3)).finished();
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
    const Eigen::Vector3d position(0.1, -0.2, 0.3);
    const Eigen::Vector3d reference = body.rowwise().mean();  // of all four, as the estimator uses
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, sigma);
    Eigen::Matrix<double, 6, 6> empirical = Eigen::Matrix<double, 6, 6>::Zero();
    const int n = 40000;
    for (int k = 0; k < n; ++k) {
      Eigen::Matrix3Xd measured = (rotation * layout).colwise() + position;
      for (int i = 0; i < measured.size(); ++i) measured.data()[i] += noise(rng);
      const RigidFit fit = FitRigidTransform(layout, measured);
      ASSERT_TRUE(fit.ok());
      Eigen::Matrix<double, 6, 1> e;
      e.head<3>() = (fit.rotation * reference + fit.position) - (rotation * reference + position);
      e.tail<3>() = LogMap(Eigen::Quaterniond(fit.rotation * rotation.transpose()));
      empirical += e * e.transpose() / n;
    }
    const Eigen::Matrix<double, 6, 6> predicted = FitCovariance(layout, rotation, reference, sigma);
    // the small-noise model holds to a few percent even on the layout's weak axis (~5 degrees)
    const double tolerance = 0.05;
    EXPECT_LT((empirical - predicted).norm() / predicted.norm(), tolerance) << num_markers << " markers\n"
                                                                            << empirical << "\n\n"
                                                                            << predicted;
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(empirical(i, i), predicted(i, i), tolerance * predicted(i, i)) << num_markers << " markers, " << i;
    }
  }
}

PoseMeasurement Measure(double t, const Eigen::Quaterniond& q, const Eigen::Vector3d& p, double sigma = 0.0003) {
  PoseMeasurement m;
  m.time = t;
  m.rotation = q.toRotationMatrix();
  m.position = p;
  m.covariance = FitCovariance(LidMarkers(), m.rotation, LidMarkers().rowwise().mean(), sigma);
  return m;
}

TEST(ObjectFilter, LearnsAConstantMotionAndExtrapolatesIt) {
  ObjectFilter filter(LidMarkers().rowwise().mean());
  EXPECT_FALSE(filter.initialized());
  const Eigen::Vector3d v(0.05, -0.02, 0.01);
  const Eigen::Vector3d w(0.0, 0.0, 0.5);  // a yaw turn, world frame
  const auto pose = [&](double t) {
    // a body turning about its own origin's vertical while the origin moves straight
    return std::make_pair(Eigen::Quaterniond(ExpMap(w * t)), Eigen::Vector3d(v * t));
  };
  for (int k = 0; k < 480; ++k) {  // 2 s at 240 Hz, exact measurements
    const double t = k / 240.0;
    const auto [q, p] = pose(t);
    const ObjectFilter::Update u = filter.Add(Measure(t, q, p));
    EXPECT_EQ(u, k == 0 ? ObjectFilter::Update::kStarted : ObjectFilter::Update::kUpdated);
  }
  const double last = 479 / 240.0;
  EXPECT_DOUBLE_EQ(filter.time(), last);
  const ObjectPoseEstimate ahead = filter.Predict(last + 0.02);
  const auto [q, p] = pose(last + 0.02);
  EXPECT_LT((ahead.position - p).norm(), 1e-4);
  EXPECT_LT(AngleBetween(ahead.orientation, q), 1e-3);
  EXPECT_LT((ahead.linear_velocity - v).norm(), 0.002);
  EXPECT_LT((ahead.angular_velocity - w).norm(), 0.01);
  EXPECT_FALSE(ahead.clamped);
  // beyond max_prediction the pose is held at the limit, velocities zero
  const ObjectPoseEstimate held = filter.Predict(last + 1.0);
  EXPECT_TRUE(held.clamped);
  EXPECT_LT((held.position - pose(last + 0.25).second).norm(), 1e-3);
  EXPECT_EQ(held.linear_velocity.norm(), 0.0);
}

TEST(ObjectFilter, AveragesNoiseDown) {
  // a still object: the filtered pose is far better than one frame's (the layout's weak axis
  // gives one frame ~5 degrees and ~5 mm at the centre).
  ObjectFilter filter(LidMarkers().rowwise().mean());
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d p(0.0, 0.0, 0.06);
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.0003);
  double frame2 = 0, filtered2 = 0;
  int n = 0;
  for (int k = 0; k < 2400; ++k) {
    const double t = k / 240.0;
    Eigen::Matrix3Xd measured = (q.toRotationMatrix() * LidMarkers()).colwise() + p;
    for (int i = 0; i < measured.size(); ++i) measured.data()[i] += noise(rng);
    const RigidFit fit = FitRigidTransform(LidMarkers(), measured);
    filter.Add(Measure(t, Eigen::Quaterniond(fit.rotation), fit.position));
    if (k >= 480) {
      frame2 += (fit.position - p).squaredNorm();
      filtered2 += (filter.Predict(t).position - p).squaredNorm();
      ++n;
    }
  }
  const double frame = std::sqrt(frame2 / n), filtered = std::sqrt(filtered2 / n);
  EXPECT_GT(frame, 0.003);
  EXPECT_LT(filtered, 0.2 * frame);
  EXPECT_LT(filtered, 0.001);
}

TEST(ObjectFilter, GatesOutliersAndRestartsAfterAJump) {
  ObjectFilterSettings settings;
  settings.max_rejections = 3;
  ObjectFilter filter(LidMarkers().rowwise().mean(), settings);
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int k = 0; k < 100; ++k) filter.Add(Measure(k / 240.0, q, Eigen::Vector3d::Zero()));
  double t = 100 / 240.0;
  // one wild pose is rejected, the filter unchanged
  EXPECT_EQ(filter.Add(Measure(t, q, Eigen::Vector3d(0.02, 0, 0))), ObjectFilter::Update::kRejected);
  EXPECT_LT(filter.Predict(t).position.norm(), 1e-4);
  EXPECT_GT(filter.last_distance2(), settings.gate);
  EXPECT_EQ(filter.Add(Measure(t, q, Eigen::Vector3d::Zero())), ObjectFilter::Update::kUpdated);
  EXPECT_EQ(filter.consecutive_rejections(), 0);
  // a real jump: rejected max_rejections times, then the filter restarts there
  for (int k = 0; k < 3; ++k) {
    t += 1 / 240.0;
    EXPECT_EQ(filter.Add(Measure(t, q, Eigen::Vector3d(0.03, 0, 0))), ObjectFilter::Update::kRejected);
  }
  t += 1 / 240.0;
  EXPECT_EQ(filter.Add(Measure(t, q, Eigen::Vector3d(0.03, 0, 0))), ObjectFilter::Update::kStarted);
  EXPECT_LT((filter.Predict(t).position - Eigen::Vector3d(0.03, 0, 0)).norm(), 1e-9);
  // older than the last update: not used
  EXPECT_EQ(filter.Add(Measure(t - 0.01, q, Eigen::Vector3d::Zero())), ObjectFilter::Update::kOutOfOrder);
  // a long gap restarts
  EXPECT_EQ(filter.Add(Measure(t + 1.0, q, Eigen::Vector3d(0.1, 0, 0))), ObjectFilter::Update::kStarted);
}

TEST(BaseFilter, AveragesAndDetectsMoves) {
  const Eigen::Vector3d nominal(0.22, 0, 0);
  const Eigen::Quaterniond nominal_q(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
  BaseFilter filter(nominal, nominal_q);
  EXPECT_FALSE(filter.seen());
  EXPECT_EQ(filter.position(), nominal);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.0003);
  const auto noisy = [&](const Eigen::Vector3d& p) { return Eigen::Vector3d(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))); };
  double t = 0;
  for (int k = 0; k < 240; ++k, t += 1 / 240.0) {
    const BaseFilter::Update u = filter.Add(t, noisy(nominal), nominal_q);
    EXPECT_EQ(u, k == 0 ? BaseFilter::Update::kStarted : BaseFilter::Update::kAveraged);
  }
  EXPECT_LT((filter.position() - nominal).norm(), 0.0001);  // 1 s of 0.3 mm noise averaged
  // a single stray pose does not move it
  EXPECT_EQ(filter.Add(t, nominal + Eigen::Vector3d(0.02, 0, 0), nominal_q), BaseFilter::Update::kMoveSuspected);
  EXPECT_TRUE(filter.move_suspected());
  t += 1 / 240.0;
  EXPECT_EQ(filter.Add(t, noisy(nominal), nominal_q), BaseFilter::Update::kAveraged);
  EXPECT_FALSE(filter.move_suspected());
  // a move: move_frames consistent poses elsewhere
  const Eigen::Vector3d moved = nominal + Eigen::Vector3d(0.012, 0.016, 0);
  const Eigen::Quaterniond moved_q = Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitZ()) * nominal_q;
  const int frames = BaseFilterSettings{}.move_frames;
  for (int k = 0; k < frames; ++k) {
    t += 1 / 240.0;
    const BaseFilter::Update u = filter.Add(t, noisy(moved), moved_q);
    EXPECT_EQ(u, k + 1 < frames ? BaseFilter::Update::kMoveSuspected : BaseFilter::Update::kStarted) << k;
  }
  EXPECT_EQ(filter.num_moves(), 1);
  EXPECT_LT((filter.position() - moved).norm(), 0.002);
  EXPECT_LT(AngleBetween(filter.orientation(), moved_q), 0.01);
  // only rotated: also a move
  const Eigen::Quaterniond turned = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()) * moved_q;
  for (int k = 0; k < frames; ++k) filter.Add(t += 1 / 240.0, moved, turned);
  EXPECT_EQ(filter.num_moves(), 2);
  EXPECT_LT(AngleBetween(filter.orientation(), turned), 1e-9);
}

TEST(ArmStateFilter, DecodesCountsAndFiltersVelocity) {
  const ArmCalibration c = Premium10Calibration();
  ArmStateFilter filter(c);
  Eigen::Vector3d q, v;
  filter.Estimate(0.0, &q, &v);
  EXPECT_FALSE(filter.has_sample());
  EXPECT_EQ(q.norm(), 0.0);
  // a ramp in Phantom angles: p(t) = p0 + rate t
  const Eigen::Vector3d p0(0.1, 0.4, -0.3), rate(0.5, -0.2, 0.8);
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.001 * k;
    const Eigen::Vector3d p = p0 + rate * t;
    EncoderSample sample;
    sample.time = t;
    sample.counts = AnglesToCounts({p[0], p[1], p[2]}, c);
    ASSERT_EQ(filter.Add(sample), InputStatus::kAccepted);
  }
  const double step = 1.0 / c[0].CountsPerRadian();
  const Eigen::Vector3d p = p0 + rate * 0.2;
  EXPECT_LT((filter.phantom_positions() - p).cwiseAbs().maxCoeff(), 0.5 * step + 1e-12);  // centered
  EXPECT_LT((filter.phantom_velocities() - rate).cwiseAbs().maxCoeff(), 0.05);
  // model joints: θ = T p, extrapolated by at most max_extrapolation
  filter.Estimate(0.2 + 0.001, &q, &v);
  const Eigen::Vector3d expected = ToModelJoints(Eigen::Vector3d(p + 0.001 * rate));
  EXPECT_LT((q - expected).cwiseAbs().maxCoeff(), 2 * step + 1e-4);
  EXPECT_LT((v - ToModelJoints(rate)).cwiseAbs().maxCoeff(), 0.1);
  Eigen::Vector3d far;
  filter.Estimate(10.0, &far, &v);
  EXPECT_LT((far - ToModelJoints(Eigen::Vector3d(p + 0.002 * rate))).cwiseAbs().maxCoeff(), 2 * step + 1e-4);
  // repeated, old and non-finite samples
  EncoderSample sample;
  sample.time = 0.2;
  EXPECT_EQ(filter.Add(sample), InputStatus::kDuplicate);
  sample.time = 0.1;
  EXPECT_EQ(filter.Add(sample), InputStatus::kOutOfOrder);
  sample.time = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(filter.Add(sample), InputStatus::kNonFinite);
  EXPECT_DOUBLE_EQ(filter.sample_time(), 0.2);
  ArmCalibration broken = c;
  broken[1].cable_ratio = 0;
  EXPECT_THROW(ArmStateFilter{broken}, std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
