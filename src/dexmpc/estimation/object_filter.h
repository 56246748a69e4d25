/// \file
/// The object's pose and velocity from motion-capture poses: an error-state Kalman filter with a
/// constant-velocity model in translation and in rotation.
///
/// The state is the position p of a reference point of the body (normally the centroid of its
/// markers, where the translation measured by Procrustes does not correlate with the rotation),
/// its velocity v, the orientation q (unit quaternion, body to world) and the angular velocity w
/// (world frame). Errors are the 12-vector e = (dp, dv, dth, dw), with q_true = exp(dth) q (dth in
/// the world frame). Between measurements (dt = time step, I = 3x3 identity):
/// ```
///   p += v dt,   q = exp(w dt) q,   v, w constant
///   P = F P F' + Q,  F = [I dt I 0 0; 0 I 0 0; 0 0 I dt I; 0 0 0 I]
///   Q = [qa G11 I, qa G12 I, 0, 0; qa G12 I, qa G22 I, 0, 0; 0, 0, G11 Qr, G12 Qr; 0, 0, G12 Qr, G22 Qr]
///   G11 = dt^3/3, G12 = dt^2/2, G22 = dt,   Qr = diag(qt, qt, qy) (world x, y, z)
/// ```
/// with qa = acceleration_noise^2, qt = tilt_acceleration_noise^2, qy = yaw_acceleration_noise^2
/// (white accelerations).
/// A measurement is a pose (p_m of the reference point, q_m) with a 6x6 covariance Rm (from the
/// marker geometry: FitCovariance). Innovation y = (p_m - p, log(q_m q^-1)), H = [I 0 0 0; 0 0 I 0],
/// ```
///   S = H P H' + Rm,   d2 = y' S^-1 y     (squared Mahalanobis distance, 6 degrees of freedom)
///   K = P H' S^-1,  e = K y,  p += dp, v += dv, q = exp(dth) q, w += dw,
///   P = (I - K H) P (I - K H)' + K Rm K'                                          (Joseph form)
/// ```
/// A measurement with d2 > gate is rejected (the filter is unchanged); after max_rejections
/// consecutive rejections, or a measurement more than reinit_gap after the last accepted one, the
/// filter restarts from the measurement (zero velocity).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dexmpc {

struct ObjectFilterSettings {
  double acceleration_noise = 0.15;         ///< sqrt of the white acceleration's density (m/s^2/sqrt(Hz))
  /// The same for the angular acceleration about the world's horizontal axes (tilting) and about
  /// its vertical (turning), in rad/s^2/sqrt(Hz). Tilt is filtered harder: a 6 cm lever turns its
  /// error into position error at the object's centre. Measured on the world lifts (docs/
  /// estimation.md): 0.05 / 0.03 / 0.3 lagged the grasped object's jerks, 0.5-1 everywhere was
  /// noisier; both gave larger errors than these.
  double tilt_acceleration_noise = 0.1;
  double yaw_acceleration_noise = 0.3;
  double initial_velocity_std = 0.2;        ///< velocity std at (re)start (m/s)
  double initial_angular_velocity_std = 2.0;  ///< angular velocity std at (re)start (rad/s)
  double gate = 50.0;                       ///< largest accepted squared Mahalanobis distance (6 dof)
  int max_rejections = 2;                   ///< consecutive rejections before restarting (a
                                            ///< jerk the model missed: restart within 12.5 ms)
  double reinit_gap = 0.25;                 ///< a longer gap since the last accepted pose restarts (s)
  double max_prediction = 0.25;             ///< poses are extrapolated at most this far (s)
};

/// A pose measurement of the body: body origin pose (the Procrustes fit) and the covariance of
/// (reference point position, world rotation vector), in that order.
struct PoseMeasurement {
  double time = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< the body origin
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

/// The covariance of a Procrustes fit of the markers body_points (columns, body frame) with
/// isotropic noise of std sigma per coordinate, linearized at rotation: for the position of
/// reference_point (body frame) and the world-frame rotation error. With c the markers' centroid,
/// r_i = b_i - c, J = sum(|r_i|^2 I - r_i r_i') and L = [R (reference - c)]x:
/// ```
///   cov(dth) = sigma^2 R J^-1 R',  cov(dp) = sigma^2 / n I + L cov(dth) L',  cov(dp, dth) = -L cov(dth)
/// ```
Eigen::Matrix<double, 6, 6> FitCovariance(const Eigen::Ref<const Eigen::Matrix3Xd>& body_points,
                                          const Eigen::Matrix3d& rotation,
                                          const Eigen::Vector3d& reference_point, double sigma);

/// The filter's pose and velocities of the body origin at some time.
struct ObjectPoseEstimate {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();         ///< body origin, world (m)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< of the body origin, world (m/s)
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< world frame (rad/s)
  bool clamped = false;  ///< the time was more than max_prediction from the last update: the pose
                         ///< is held at the limit and the velocities are zero
};

class ObjectFilter {
 public:
  enum class Update {
    kStarted,      ///< the filter (re)started from this measurement
    kUpdated,      ///< the measurement was fused
    kRejected,     ///< the measurement was too far from the prediction: not used
    kOutOfOrder,   ///< older than the last update: not used
  };

  /// reference_point: the body-frame point whose position the filter tracks (normally the
  /// markers' centroid). Throws std::invalid_argument naming a bad setting.
  explicit ObjectFilter(const Eigen::Vector3d& reference_point, const ObjectFilterSettings& settings = {});

  Update Add(const PoseMeasurement& measurement);

  bool initialized() const { return initialized_; }
  double time() const { return time_; }  ///< of the last accepted measurement
  int consecutive_rejections() const { return rejections_; }
  /// The squared Mahalanobis distance of the last measurement given (diagnostic).
  double last_distance2() const { return last_distance2_; }

  /// The pose and velocities at time t (extrapolated by the constant-velocity model, at most
  /// max_prediction from time()). Identity/zero before the first measurement.
  ObjectPoseEstimate Predict(double t) const;

  /// 12x12 covariance of (dp, dv, dth, dw) at time().
  const Eigen::Matrix<double, 12, 12>& covariance() const { return covariance_; }
  const Eigen::Vector3d& reference_point() const { return reference_point_; }

  void Reset() { initialized_ = false; rejections_ = 0; }

 private:
  using Matrix12 = Eigen::Matrix<double, 12, 12>;
  void Start(const PoseMeasurement& m, const Eigen::Vector3d& reference_position);

  Eigen::Vector3d reference_point_;
  ObjectFilterSettings settings_;
  bool initialized_ = false;
  double time_ = 0;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();  // of the reference point
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_velocity_ = Eigen::Vector3d::Zero();
  Matrix12 covariance_ = Matrix12::Identity();
  int rejections_ = 0;
  double last_distance2_ = 0;
};

}  // namespace dexmpc
