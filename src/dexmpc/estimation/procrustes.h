/// \file
/// The rigid transform that best maps a body's marker layout onto measured marker
/// positions (orthogonal Procrustes / Kabsch, with the reflection fix).
#pragma once

#include <limits>
#include <string_view>

#include <Eigen/Core>

namespace dexmpc {

/// Why a rigid fit succeeded or failed.
enum class FitStatus {
  kOk,             ///< the fit is valid
  kSizeMismatch,   ///< body, measured (and weight) counts differ
  kTooFewPoints,   ///< fewer than 3 points (with positive weight)
  kInvalidWeight,  ///< a weight is negative or not finite, or all weights are zero
  kNonFinite,      ///< a coordinate is NaN or infinite
  kDegenerate,     ///< the points are coincident or collinear: the rotation is not unique
};

/// A short lowercase name for the status, such as "too few points".
std::string_view FitStatusName(FitStatus status);

/// The pose (R, p) that maps body-frame points b onto measured points m as
/// m ~ R b + p. When status is not kOk the pose is the identity, the quaternion
/// is (1, 0, 0, 0) and rms_residual is +infinity; no field is ever NaN.
struct RigidFit {
  FitStatus status = FitStatus::kTooFewPoints;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// The rotation as a unit quaternion in MuJoCo's (w, x, y, z) order, with w >= 0.
  Eigen::Vector4d quaternion = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  /// The root mean square of |R b_i + p - m_i| over the points (weighted when
  /// weights are given: sqrt(sum w_i r_i^2 / sum w_i)).
  double rms_residual = std::numeric_limits<double>::infinity();

  bool ok() const { return status == FitStatus::kOk; }
};

/// Relative size below which the second singular value of the cross-covariance
/// (against the first) counts as zero, i.e. the points as collinear. Since those
/// singular values scale with squared extents, this flags point sets whose
/// thickness across their main axis is below about 1e-5 of their length.
inline constexpr double kCollinearityTolerance = 1e-10;

/// Returns the rotation R and translation p minimizing sum_i |R b_i + p - m_i|^2,
/// where column i of body_points is b_i and column i of measured_points is m_i.
/// R is always a proper rotation (det R = +1), also when the unconstrained
/// optimum would be a reflection. Needs at least 3 pairs that are not collinear;
/// anything else is reported through status, never thrown. Does not allocate.
RigidFit FitRigidTransform(const Eigen::Ref<const Eigen::Matrix3Xd>& body_points,
                           const Eigen::Ref<const Eigen::Matrix3Xd>& measured_points);

/// As above, minimizing sum_i w_i |R b_i + p - m_i|^2. Weights must be finite
/// and non-negative; points of zero weight are ignored, and at least 3 points of
/// positive weight are needed.
RigidFit FitRigidTransform(const Eigen::Ref<const Eigen::Matrix3Xd>& body_points,
                           const Eigen::Ref<const Eigen::Matrix3Xd>& measured_points,
                           const Eigen::Ref<const Eigen::VectorXd>& weights);

}  // namespace dexmpc
