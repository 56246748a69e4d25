#include "dexmpc/estimation/procrustes.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace dexmpc {
namespace {

RigidFit Failure(FitStatus status) {
  RigidFit fit;
  fit.status = status;
  fit.rms_residual = std::numeric_limits<double>::infinity();
  return fit;
}

// weights == nullptr gives every point weight 1.
RigidFit Fit(const Eigen::Ref<const Eigen::Matrix3Xd>& body,
             const Eigen::Ref<const Eigen::Matrix3Xd>& measured,
             const Eigen::Ref<const Eigen::VectorXd>* weights) {
  const Eigen::Index n = body.cols();
  if (measured.cols() != n || (weights != nullptr && weights->size() != n)) {
    return Failure(FitStatus::kSizeMismatch);
  }
  if (!body.allFinite() || !measured.allFinite()) return Failure(FitStatus::kNonFinite);

  Eigen::Index num_positive = n;
  double total_weight = static_cast<double>(n);
  if (weights != nullptr) {
    num_positive = 0;
    total_weight = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double w = (*weights)(i);
      if (!std::isfinite(w) || w < 0.0) return Failure(FitStatus::kInvalidWeight);
      if (w > 0.0) ++num_positive;
      total_weight += w;
    }
    if (n > 0 && num_positive == 0) return Failure(FitStatus::kInvalidWeight);
  }
  if (num_positive < 3) return Failure(FitStatus::kTooFewPoints);
  const auto weight = [weights](Eigen::Index i) { return weights ? (*weights)(i) : 1.0; };

  // weighted centroids, then the cross-covariance of the centred sets.
  Eigen::Vector3d body_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d measured_mean = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    body_mean += weight(i) * body.col(i);
    measured_mean += weight(i) * measured.col(i);
  }
  body_mean /= total_weight;
  measured_mean /= total_weight;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    covariance.noalias() +=
        weight(i) * (measured.col(i) - measured_mean) * (body.col(i) - body_mean).transpose();
  }
  if (!covariance.allFinite()) return Failure(FitStatus::kNonFinite);

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d& singular = svd.singularValues();
  // rank < 2 (coincident or collinear points) leaves a rotation about the line free.
  if (!(singular(1) > kCollinearityTolerance * singular(0))) return Failure(FitStatus::kDegenerate);

  // flip the axis of the smallest singular value when U V' is a reflection.
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  const double sign = (u.determinant() * v.determinant() < 0.0) ? -1.0 : 1.0;
  const Eigen::Vector3d fix(1.0, 1.0, sign);

  RigidFit fit;
  fit.status = FitStatus::kOk;
  fit.rotation.noalias() = u * fix.asDiagonal() * v.transpose();
  fit.position = measured_mean - fit.rotation * body_mean;

  double weighted_squares = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    weighted_squares +=
        weight(i) * (fit.rotation * body.col(i) + fit.position - measured.col(i)).squaredNorm();
  }
  fit.rms_residual = std::sqrt(weighted_squares / total_weight);

  Eigen::Quaterniond q(fit.rotation);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  fit.quaternion = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  return fit;
}

}  // namespace

std::string_view FitStatusName(FitStatus status) {
  switch (status) {
    case FitStatus::kOk:
      return "ok";
    case FitStatus::kSizeMismatch:
      return "size mismatch";
    case FitStatus::kTooFewPoints:
      return "too few points";
    case FitStatus::kInvalidWeight:
      return "invalid weight";
    case FitStatus::kNonFinite:
      return "non-finite coordinate";
    case FitStatus::kDegenerate:
      return "degenerate (coincident or collinear) points";
  }
  return "unknown";
}

RigidFit FitRigidTransform(const Eigen::Ref<const Eigen::Matrix3Xd>& body_points,
                           const Eigen::Ref<const Eigen::Matrix3Xd>& measured_points) {
  return Fit(body_points, measured_points, nullptr);
}

RigidFit FitRigidTransform(const Eigen::Ref<const Eigen::Matrix3Xd>& body_points,
                           const Eigen::Ref<const Eigen::Matrix3Xd>& measured_points,
                           const Eigen::Ref<const Eigen::VectorXd>& weights) {
  return Fit(body_points, measured_points, &weights);
}

}  // namespace dexmpc
