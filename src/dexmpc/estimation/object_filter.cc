#include "dexmpc/estimation/object_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "dexmpc/estimation/rotation.h"

namespace dexmpc {

Eigen::Matrix<double, 6, 6> FitCovariance(const Eigen::Ref<const Eigen::Matrix3Xd>& body_points,
                                          const Eigen::Matrix3d& rotation,
                                          const Eigen::Vector3d& reference_point, double sigma) {
  const int n = static_cast<int>(body_points.cols());
  const Eigen::Vector3d centroid = body_points.rowwise().mean();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r = body_points.col(i) - centroid;
    inertia += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
  }
  const double s2 = sigma * sigma;
  const Eigen::Matrix3d rotation_cov = s2 * rotation * inertia.inverse() * rotation.transpose();
  const Eigen::Matrix3d lever = Skew(rotation * (reference_point - centroid));
  Eigen::Matrix<double, 6, 6> cov;
  cov.topLeftCorner<3, 3>() =
      (s2 / n) * Eigen::Matrix3d::Identity() + lever * rotation_cov * lever.transpose();
  cov.topRightCorner<3, 3>() = -lever * rotation_cov;
  cov.bottomLeftCorner<3, 3>() = cov.topRightCorner<3, 3>().transpose();
  cov.bottomRightCorner<3, 3>() = rotation_cov;
  return cov;
}

ObjectFilter::ObjectFilter(const Eigen::Vector3d& reference_point, const ObjectFilterSettings& settings)
    : reference_point_(reference_point), settings_(settings) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!reference_point_.allFinite()) throw std::invalid_argument("ObjectFilter: reference point is not finite");
  if (!positive(settings_.acceleration_noise) || !positive(settings_.tilt_acceleration_noise) ||
      !positive(settings_.yaw_acceleration_noise) ||
      !positive(settings_.initial_velocity_std) || !positive(settings_.initial_angular_velocity_std) ||
      !positive(settings_.gate) || !positive(settings_.reinit_gap) ||
      !std::isfinite(settings_.max_prediction) || settings_.max_prediction < 0.0) {
    throw std::invalid_argument(
        "ObjectFilterSettings: noises, initial stds, gate and reinit_gap must be positive, "
        "max_prediction >= 0");
  }
  if (settings_.max_rejections < 0) throw std::invalid_argument("ObjectFilterSettings: max_rejections must be >= 0");
}

void ObjectFilter::Start(const PoseMeasurement& m, const Eigen::Vector3d& reference_position) {
  initialized_ = true;
  rejections_ = 0;
  time_ = m.time;
  position_ = reference_position;
  velocity_.setZero();
  orientation_ = Eigen::Quaterniond(m.rotation).normalized();
  angular_velocity_.setZero();
  covariance_.setZero();
  covariance_.block<3, 3>(0, 0) = m.covariance.topLeftCorner<3, 3>();
  covariance_.block<3, 3>(0, 6) = m.covariance.topRightCorner<3, 3>();
  covariance_.block<3, 3>(6, 0) = m.covariance.bottomLeftCorner<3, 3>();
  covariance_.block<3, 3>(6, 6) = m.covariance.bottomRightCorner<3, 3>();
  const double v2 = settings_.initial_velocity_std * settings_.initial_velocity_std;
  const double w2 = settings_.initial_angular_velocity_std * settings_.initial_angular_velocity_std;
  covariance_.block<3, 3>(3, 3) = v2 * Eigen::Matrix3d::Identity();
  covariance_.block<3, 3>(9, 9) = w2 * Eigen::Matrix3d::Identity();
}

ObjectFilter::Update ObjectFilter::Add(const PoseMeasurement& m) {
  const Eigen::Vector3d measured_reference = m.rotation * reference_point_ + m.position;
  if (!initialized_ || m.time - time_ > settings_.reinit_gap) {
    Start(m, measured_reference);
    last_distance2_ = 0;
    return Update::kStarted;
  }
  const double dt = m.time - time_;
  if (dt < 0.0) return Update::kOutOfOrder;

  // predict the state and covariance to the measurement's time.
  const Eigen::Vector3d position = position_ + dt * velocity_;
  const Eigen::Quaterniond orientation = (ExpMap(dt * angular_velocity_) * orientation_).normalized();
  Matrix12 f = Matrix12::Identity();
  f.block<3, 3>(0, 3).diagonal().setConstant(dt);
  f.block<3, 3>(6, 9).diagonal().setConstant(dt);
  Matrix12 q = Matrix12::Zero();
  const double qa = settings_.acceleration_noise * settings_.acceleration_noise;
  const double qt = settings_.tilt_acceleration_noise * settings_.tilt_acceleration_noise;
  const double qy = settings_.yaw_acceleration_noise * settings_.yaw_acceleration_noise;
  const double g11 = dt * dt * dt / 3.0, g12 = dt * dt / 2.0, g22 = dt;
  for (int k = 0; k < 3; ++k) {
    const double qr = k == 2 ? qy : qt;
    q(k, k) = qa * g11;
    q(k, 3 + k) = q(3 + k, k) = qa * g12;
    q(3 + k, 3 + k) = qa * g22;
    q(6 + k, 6 + k) = qr * g11;
    q(6 + k, 9 + k) = q(9 + k, 6 + k) = qr * g12;
    q(9 + k, 9 + k) = qr * g22;
  }
  const Matrix12 p = f * covariance_ * f.transpose() + q;

  // innovation and its covariance: H picks (dp, dth).
  Eigen::Matrix<double, 6, 1> y;
  y.head<3>() = measured_reference - position;
  y.tail<3>() = LogMap(Eigen::Quaterniond(m.rotation) * orientation.conjugate());
  Eigen::Matrix<double, 12, 6> ph;  // P H'
  ph.leftCols<3>() = p.middleCols<3>(0);
  ph.rightCols<3>() = p.middleCols<3>(6);
  Eigen::Matrix<double, 6, 6> s;
  s.topRows<3>() = ph.middleRows<3>(0);
  s.bottomRows<3>() = ph.middleRows<3>(6);
  s += m.covariance;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> s_ldlt(s);
  const Eigen::Matrix<double, 6, 1> s_inv_y = s_ldlt.solve(y);
  last_distance2_ = y.dot(s_inv_y);
  if (!(last_distance2_ <= settings_.gate)) {
    ++rejections_;
    if (rejections_ > settings_.max_rejections) {
      Start(m, measured_reference);
      return Update::kStarted;
    }
    return Update::kRejected;
  }
  rejections_ = 0;

  const Eigen::Matrix<double, 12, 6> k = s_ldlt.solve(ph.transpose()).transpose();
  const Eigen::Matrix<double, 12, 1> e = k * y;
  position_ = position + e.segment<3>(0);
  velocity_ += e.segment<3>(3);
  orientation_ = (ExpMap(e.segment<3>(6)) * orientation).normalized();
  angular_velocity_ += e.segment<3>(9);
  Eigen::Matrix<double, 12, 12> ikh = Matrix12::Identity();
  ikh.middleCols<3>(0) -= k.leftCols<3>();
  ikh.middleCols<3>(6) -= k.rightCols<3>();
  covariance_ = ikh * p * ikh.transpose() + k * m.covariance * k.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose()).eval();
  time_ = m.time;
  return Update::kUpdated;
}

ObjectPoseEstimate ObjectFilter::Predict(double t) const {
  ObjectPoseEstimate out;
  if (!initialized_) return out;
  double dt = std::isfinite(t) ? t - time_ : 0.0;
  if (std::abs(dt) > settings_.max_prediction) {
    dt = std::clamp(dt, -settings_.max_prediction, settings_.max_prediction);
    out.clamped = true;
  }
  const Eigen::Vector3d reference = position_ + dt * velocity_;
  out.orientation = (ExpMap(dt * angular_velocity_) * orientation_).normalized();
  const Eigen::Vector3d arm = out.orientation * reference_point_;
  out.position = reference - arm;
  if (!out.clamped) {
    out.angular_velocity = angular_velocity_;
    out.linear_velocity = velocity_ - angular_velocity_.cross(arm);
  }
  return out;
}

}  // namespace dexmpc
