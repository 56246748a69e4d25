#include "dexmpc/estimation/procrustes.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "../common/random_geometry.h"

namespace dexmpc {
namespace {

constexpr double kNoise = 0.0003;  // 0.3 mm, the mocap noise level

using testing::RandomRotation;
using testing::UniformVector;

Eigen::Matrix3Xd Transform(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position,
                           const Eigen::Matrix3Xd& points) {
  return (rotation * points).colwise() + position;
}

void AddNoise(std::mt19937& rng, double sigma, Eigen::Matrix3Xd* points) {
  std::normal_distribution<double> normal(0.0, sigma);
  for (Eigen::Index i = 0; i < points->size(); ++i) points->data()[i] += normal(rng);
}

double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// The lid layout of the project: 4 markers within a 35 mm disk at z = 0.
Eigen::Matrix3Xd LidLayout() {
  Eigen::Matrix3Xd layout(3, 4);
  layout << 0.016, -0.009, 0.013, -0.019,  //
      0.028, 0.033, -0.032, -0.012,        //
      0.0, 0.0, 0.0, 0.0;
  return layout;
}

// The sign of det(U V') of the unconstrained (reflection-allowing) solution.
double NaiveDeterminant(const Eigen::Matrix3Xd& body, const Eigen::Matrix3Xd& measured) {
  const Eigen::Matrix3Xd b = body.colwise() - body.rowwise().mean();
  const Eigen::Matrix3Xd m = measured.colwise() - measured.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m * b.transpose(),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  return (svd.matrixU() * svd.matrixV().transpose()).determinant();
}

void ExpectNoNan(const RigidFit& fit) {
  EXPECT_TRUE(fit.rotation.allFinite());
  EXPECT_TRUE(fit.position.allFinite());
  EXPECT_TRUE(fit.quaternion.allFinite());
  EXPECT_FALSE(std::isnan(fit.rms_residual));
}

TEST(FitRigidTransformTest, RecoversRandomPosesExactlyWithoutNoise) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> count(3, 10);
  for (int trial = 0; trial < 1000; ++trial) {
    const int n = count(rng);
    Eigen::Matrix3Xd body(3, n);
    for (int i = 0; i < n; ++i) body.col(i) = UniformVector(rng, 0.1);
    const Eigen::Matrix3d rotation = RandomRotation(rng);
    const Eigen::Vector3d position = UniformVector(rng, 1.0);

    const RigidFit fit = FitRigidTransform(body, Transform(rotation, position, body));
    ASSERT_TRUE(fit.ok()) << FitStatusName(fit.status) << " in trial " << trial;
    EXPECT_LT((fit.rotation - rotation).norm(), 1e-9) << "trial " << trial;
    EXPECT_LT((fit.position - position).norm(), 1e-9) << "trial " << trial;
    EXPECT_LT(fit.rms_residual, 1e-9);
    EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
    // the quaternion is (w, x, y, z), unit, w >= 0, and encodes the same rotation.
    const Eigen::Quaterniond q(fit.quaternion(0), fit.quaternion(1), fit.quaternion(2),
                               fit.quaternion(3));
    EXPECT_NEAR(fit.quaternion.norm(), 1.0, 1e-12);
    EXPECT_GE(fit.quaternion(0), 0.0);
    EXPECT_LT((q.toRotationMatrix() - rotation).norm(), 1e-9);
  }
}

TEST(FitRigidTransformTest, QuaternionIsInMujocoOrder) {
  const Eigen::Matrix3Xd body = LidLayout();
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(std::numbers::pi / 2.0, Eigen::Vector3d::UnitZ()).matrix();
  const RigidFit fit = FitRigidTransform(body, Transform(rotation, Eigen::Vector3d::Zero(), body));
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit.quaternion(0), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(fit.quaternion(1), 0.0, 1e-12);
  EXPECT_NEAR(fit.quaternion(2), 0.0, 1e-12);
  EXPECT_NEAR(fit.quaternion(3), std::sqrt(0.5), 1e-12);
}

TEST(FitRigidTransformTest, NoisyMarkersGiveNoiseLevelError) {
  std::mt19937 rng(12);
  const Eigen::Matrix3Xd body = LidLayout();
  double max_position_error = 0.0;
  double max_angle_error = 0.0;
  double sum_squared_position_error = 0.0;
  double sum_squared_residual = 0.0;
  constexpr int kTrials = 1000;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Matrix3d rotation = RandomRotation(rng);
    const Eigen::Vector3d position = UniformVector(rng, 0.2);
    Eigen::Matrix3Xd measured = Transform(rotation, position, body);
    AddNoise(rng, kNoise, &measured);

    const RigidFit fit = FitRigidTransform(body, measured);
    ASSERT_TRUE(fit.ok());
    const double position_error = (fit.position - position).norm();
    max_position_error = std::max(max_position_error, position_error);
    max_angle_error = std::max(max_angle_error, AngleBetween(fit.rotation, rotation));
    sum_squared_position_error += position_error * position_error;
    sum_squared_residual += fit.rms_residual * fit.rms_residual;
  }
  // 4 markers: the centroid error is about 0.3 mm * sqrt(3 / 4) = 0.26 mm rms.
  EXPECT_LT(std::sqrt(sum_squared_position_error / kTrials), 0.35e-3);
  EXPECT_LT(max_position_error, 1e-3);
  // 0.3 mm over a ~30 mm lever arm is ~0.01 rad; allow the tail of 1000 trials.
  EXPECT_LT(max_angle_error, 0.05);
  // the residual has 3n - 6 = 6 degrees of freedom over n = 4 markers.
  EXPECT_NEAR(std::sqrt(sum_squared_residual / kTrials), kNoise * std::sqrt(6.0 / 4.0), 0.05e-3);
}

// Planar layouts with noise give a rank-2 cross-covariance whose third singular
// vectors have arbitrary signs, so U V' is often a reflection; nearly planar
// layouts with noise flip it too. All must give a proper rotation and the pose.
TEST(FitRigidTransformTest, ReflectionOfTheNaiveSolutionIsFixed) {
  std::mt19937 rng(13);
  Eigen::Matrix3Xd nearly_planar = LidLayout();
  nearly_planar.row(2) << 0.0001, -0.0001, 0.0001, -0.0001;  // 0.1 mm out of plane
  for (const double noise : {0.0, kNoise}) {
    for (const Eigen::Matrix3Xd& body : {LidLayout(), nearly_planar}) {
      int naive_reflections = 0;
      for (int trial = 0; trial < 500; ++trial) {
        const Eigen::Matrix3d rotation = RandomRotation(rng);
        const Eigen::Vector3d position = UniformVector(rng, 0.2);
        Eigen::Matrix3Xd measured = Transform(rotation, position, body);
        AddNoise(rng, noise, &measured);
        if (NaiveDeterminant(body, measured) < 0.0) ++naive_reflections;

        const RigidFit fit = FitRigidTransform(body, measured);
        ASSERT_TRUE(fit.ok());
        EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
        const double tolerance = noise == 0.0 ? 1e-9 : 0.05;
        EXPECT_LT(AngleBetween(fit.rotation, rotation), tolerance) << "trial " << trial;
        EXPECT_LT((fit.position - position).norm(), noise == 0.0 ? 1e-9 : 1e-3);
      }
      // with noise, the case this test is about does occur (noise-free data gives
      // a cross-covariance R S with S symmetric, whose SVD is not a reflection).
      if (noise > 0.0) {
        EXPECT_GT(naive_reflections, 50);
      }
    }
  }
}

TEST(FitRigidTransformTest, MirroredPointsStillGiveAProperRotation) {
  Eigen::Matrix3Xd body(3, 4);
  body << 0.0, 0.05, 0.0, 0.0,  //
      0.0, 0.0, 0.04, 0.0,      //
      0.0, 0.0, 0.0, 0.03;
  const Eigen::Matrix3Xd mirrored = Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal() * body;
  ASSERT_LT(NaiveDeterminant(body, mirrored), 0.0);
  const RigidFit fit = FitRigidTransform(body, mirrored);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((fit.rotation.transpose() * fit.rotation - Eigen::Matrix3d::Identity()).norm(), 0.0,
              1e-12);
  EXPECT_GT(fit.rms_residual, 1e-3);  // no rotation maps a tetrahedron onto its mirror
}

TEST(FitRigidTransformTest, DegenerateInputIsReportedNotCrashed) {
  const Eigen::Matrix3Xd two = LidLayout().leftCols(2);
  RigidFit fit = FitRigidTransform(two, two);
  EXPECT_EQ(fit.status, FitStatus::kTooFewPoints);
  EXPECT_FALSE(fit.ok());
  ExpectNoNan(fit);

  fit = FitRigidTransform(Eigen::Matrix3Xd(3, 0), Eigen::Matrix3Xd(3, 0));
  EXPECT_EQ(fit.status, FitStatus::kTooFewPoints);
  ExpectNoNan(fit);

  Eigen::Matrix3Xd collinear(3, 5);
  for (int i = 0; i < 5; ++i) collinear.col(i) = Eigen::Vector3d(0.1, -0.2, 0.05) * i;
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).matrix();
  fit = FitRigidTransform(collinear, Transform(rotation, Eigen::Vector3d(1, 2, 3), collinear));
  EXPECT_EQ(fit.status, FitStatus::kDegenerate);
  ExpectNoNan(fit);

  // a non-collinear layout measured on a line (or at one point) is degenerate too.
  const Eigen::Matrix3Xd lid = LidLayout();
  fit = FitRigidTransform(lid, collinear.leftCols(4));
  EXPECT_EQ(fit.status, FitStatus::kDegenerate);
  fit = FitRigidTransform(lid, Eigen::Matrix3Xd::Constant(3, 4, 0.5));
  EXPECT_EQ(fit.status, FitStatus::kDegenerate);
  ExpectNoNan(fit);

  fit = FitRigidTransform(lid, lid.leftCols(3));
  EXPECT_EQ(fit.status, FitStatus::kSizeMismatch);

  Eigen::Matrix3Xd with_nan = lid;
  with_nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  fit = FitRigidTransform(lid, with_nan);
  EXPECT_EQ(fit.status, FitStatus::kNonFinite);
  ExpectNoNan(fit);
  EXPECT_EQ(fit.rms_residual, std::numeric_limits<double>::infinity());
}

TEST(FitRigidTransformTest, WeightsAreValidated) {
  const Eigen::Matrix3Xd lid = LidLayout();
  EXPECT_EQ(FitRigidTransform(lid, lid, Eigen::Vector4d(1, 1, -1, 1)).status,
            FitStatus::kInvalidWeight);
  EXPECT_EQ(FitRigidTransform(lid, lid, Eigen::Vector4d(1, 1, NAN, 1)).status,
            FitStatus::kInvalidWeight);
  EXPECT_EQ(FitRigidTransform(lid, lid, Eigen::Vector4d::Zero()).status, FitStatus::kInvalidWeight);
  EXPECT_EQ(FitRigidTransform(lid, lid, Eigen::Vector4d(1, 0, 1, 0)).status,
            FitStatus::kTooFewPoints);
  EXPECT_EQ(FitRigidTransform(lid, lid, Eigen::Vector3d(1, 1, 1)).status, FitStatus::kSizeMismatch);
}

TEST(FitRigidTransformTest, WeightsActAsRepeatedPointsAndZeroWeightIsIgnored) {
  std::mt19937 rng(14);
  const Eigen::Matrix3Xd body = LidLayout();
  const Eigen::Matrix3d rotation = RandomRotation(rng);
  const Eigen::Vector3d position = UniformVector(rng, 0.2);
  Eigen::Matrix3Xd measured = Transform(rotation, position, body);
  AddNoise(rng, kNoise, &measured);

  // weight 2 on marker 0 equals listing marker 0 twice.
  Eigen::Matrix3Xd body_repeated(3, 5);
  Eigen::Matrix3Xd measured_repeated(3, 5);
  body_repeated << body, body.col(0);
  measured_repeated << measured, measured.col(0);
  const RigidFit weighted = FitRigidTransform(body, measured, Eigen::Vector4d(2, 1, 1, 1));
  const RigidFit repeated = FitRigidTransform(body_repeated, measured_repeated);
  ASSERT_TRUE(weighted.ok());
  ASSERT_TRUE(repeated.ok());
  EXPECT_LT((weighted.rotation - repeated.rotation).norm(), 1e-12);
  EXPECT_LT((weighted.position - repeated.position).norm(), 1e-12);
  EXPECT_NEAR(weighted.rms_residual, repeated.rms_residual, 1e-12);
  const RigidFit unweighted = FitRigidTransform(body, measured);
  EXPECT_GT((weighted.position - unweighted.position).norm(), 1e-9);

  // an outlier of weight zero changes nothing.
  Eigen::Matrix3Xd body_outlier(3, 5);
  Eigen::Matrix3Xd measured_outlier(3, 5);
  body_outlier << body, Eigen::Vector3d(0.0, 0.0, 0.05);
  measured_outlier << Transform(rotation, position, body), Eigen::Vector3d(5.0, 5.0, 5.0);
  Eigen::VectorXd weights = Eigen::VectorXd::Ones(5);
  weights(4) = 0.0;
  const RigidFit ignored = FitRigidTransform(body_outlier, measured_outlier, weights);
  ASSERT_TRUE(ignored.ok());
  EXPECT_LT((ignored.rotation - rotation).norm(), 1e-9);
  EXPECT_LT((ignored.position - position).norm(), 1e-9);
  EXPECT_LT(ignored.rms_residual, 1e-9);
}

TEST(FitRigidTransformTest, StatusNamesAreDistinct) {
  std::set<std::string> names;
  for (const FitStatus status :
       {FitStatus::kOk, FitStatus::kSizeMismatch, FitStatus::kTooFewPoints,
        FitStatus::kInvalidWeight, FitStatus::kNonFinite, FitStatus::kDegenerate}) {
    const std::string name(FitStatusName(status));
    EXPECT_FALSE(name.empty());
    names.insert(name);
  }
  EXPECT_EQ(names.size(), 6u);
}

}  // namespace
}  // namespace dexmpc
