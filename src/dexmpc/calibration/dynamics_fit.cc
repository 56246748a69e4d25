#include "dexmpc/calibration/dynamics_fit.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>

#include <Eigen/Dense>

#include "dexmpc/core/model.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

// The order in which columns are tried: what a base parameter is called is the first of its group
std::vector<int> TryOrder() {
  std::vector<int> order;
  for (int k = kArmatureParameter; k < kArmDynamicsParameters; ++k) order.push_back(k);
  for (int body = kArmJoints - 1; body >= 0; --body) {
    for (int k = 0; k < kBodyParameters; ++k) order.push_back(body * kBodyParameters + k);
  }
  return order;
}

void SetArmState(const mjModel* m, mjData* d, const ModelArm& arm, const JointArray& q) {
  for (int j = 0; j < kArmJoints; ++j) d->qpos[arm.qpos_adr[j]] = q[j];
  mj_kinematics(m, d);
}

// A Fourier series of one period fitted to samples: value, first and second derivative.
class PeriodicFit {
 public:
  PeriodicFit(double period, int harmonics) : w_(2 * std::numbers::pi / period), harmonics_(harmonics) {}

  // Least squares of the samples (t, y) over the basis 1, cos k w t, sin k w t.
  template <int kSignals>
  std::vector<Eigen::VectorXd> Fit(const std::vector<double>& t, const std::vector<std::array<double, kSignals>>& y) const {
    const int n = 1 + 2 * harmonics_;
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(n, n);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, kSignals);
    Eigen::VectorXd b(n);
    for (size_t s = 0; s < t.size(); ++s) {
      Basis(t[s], 0, &b);
      gram.selfadjointView<Eigen::Lower>().rankUpdate(b);
      for (int c = 0; c < kSignals; ++c) rhs.col(c) += b * y[s][c];
    }
    const Eigen::MatrixXd coefficients = gram.selfadjointView<Eigen::Lower>().ldlt().solve(rhs);
    std::vector<Eigen::VectorXd> out;
    for (int c = 0; c < kSignals; ++c) out.push_back(coefficients.col(c));
    return out;
  }

  // The basis' `order`-th derivative at t.
  void Basis(double t, int order, Eigen::VectorXd* b) const {
    (*b)[0] = order == 0 ? 1 : 0;
    for (int k = 1; k <= harmonics_; ++k) {
      const double kw = k * w_, c = std::cos(kw * t), s = std::sin(kw * t);
      const double scale = std::pow(kw, order);
      // d/dt cos = -kw sin, d/dt sin = kw cos
      static constexpr double kCos[4][2] = {{1, 0}, {0, -1}, {-1, 0}, {0, 1}};  // (cos, sin) of cos's derivatives
      static constexpr double kSin[4][2] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0}};
      (*b)[2 * k - 1] = scale * (kCos[order][0] * c + kCos[order][1] * s);
      (*b)[2 * k] = scale * (kSin[order][0] * c + kSin[order][1] * s);
    }
  }
  int size() const { return 1 + 2 * harmonics_; }

 private:
  double w_;
  int harmonics_;
};

// Samples binned by their phase in the period, one bin per sample period: the periods averaged.
class PhaseBins {
 public:
  PhaseBins(double period, int bins) : period_(period), bins_(bins), phase_(bins, 0), count_(bins, 0) {}
  int Bin(double t) const { return std::min(bins_ - 1, static_cast<int>(std::fmod(t, period_) / period_ * bins_)); }
  void Add(double t) {
    const int b = Bin(t);
    phase_[b] += std::fmod(t, period_);
    ++count_[b];
  }
  int bins() const { return bins_; }
  int count(int b) const { return count_[b]; }
  double mean_phase(int b) const { return phase_[b] / count_[b]; }

 private:
  double period_;
  int bins_;
  std::vector<double> phase_;
  std::vector<int> count_;
};

// One window of one arm, its periods averaged and low-passed alike in the torque and the
// regressor (a Fourier series of the period through both: the same linear filter keeps
// tau = Y pi), evaluated at `points` phases of the period.
struct FilteredWindow {
  Eigen::MatrixXd y;    // 3 points x base parameters, joint-major within a point
  Eigen::VectorXd tau;  // 3 points
  int raw = 0;          // encoder samples in the window
};

FilteredWindow FilterWindow(const mjModel* m, mjData* d, const ModelArm& arm, const BaseParameters& base, const ExcitationLog& log,
                            const ExcitationWindow& window, const ArmCalibration& calibration, const DynamicsFitSettings& s,
                            const char* which) {
  std::vector<double> t;
  std::vector<JointArray> angles, torques;
  const std::vector<EncoderSample>& samples = log.encoders[arm.index];
  for (size_t k = 0; k < samples.size(); ++k) {
    if (samples[k].time < window.start || samples[k].time >= window.end) continue;
    t.push_back(samples[k].time - window.start);
    angles.push_back(ToModelJoints(CountsToAngles(samples[k].counts, calibration)));
    torques.push_back(ToModelTorques(log.torques[arm.index][k]));
  }
  const PeriodicFit motion(log.period, s.motion_harmonics), filter(log.period, s.filter_harmonics);
  const double step = t.size() > 1 ? (t.back() - t.front()) / (t.size() - 1) : log.period;
  PhaseBins bins(log.period, std::max(2 * motion.size(), static_cast<int>(std::lround(log.period / step))));
  for (double time : t) bins.Add(time);
  int covered = 0;
  for (int b = 0; b < bins.bins(); ++b) covered += bins.count(b) > 0;
  if (covered < 2 * motion.size()) {
    throw std::runtime_error(arm.name + ": the " + which + " window holds " + std::to_string(t.size()) +
                             " encoder samples, too few for the dynamics fit");
  }
  // the motion: the binned angles' Fourier series, differentiated
  std::vector<std::array<double, kArmJoints>> bin_angles(bins.bins(), {0, 0, 0});
  for (size_t k = 0; k < t.size(); ++k) {
    for (int j = 0; j < kArmJoints; ++j) bin_angles[bins.Bin(t[k])][j] += angles[k][j];
  }
  std::vector<double> phases;
  std::vector<std::array<double, kArmJoints>> means;
  for (int b = 0; b < bins.bins(); ++b) {
    if (bins.count(b) == 0) continue;
    phases.push_back(bins.mean_phase(b));
    means.push_back({bin_angles[b][0] / bins.count(b), bin_angles[b][1] / bins.count(b), bin_angles[b][2] / bins.count(b)});
  }
  const std::vector<Eigen::VectorXd> c = motion.Fit<kArmJoints>(phases, means);
  // the regressor at every sample (the Coulomb column's step where the fitted velocity turns),
  // binned with the torque
  const int columns = kArmJoints * base.size() + kArmJoints;
  std::vector<Eigen::VectorXd> bin_sum(bins.bins(), Eigen::VectorXd::Zero(columns));
  Eigen::VectorXd b0(motion.size()), b1(motion.size()), b2(motion.size());
  for (size_t k = 0; k < t.size(); ++k) {
    motion.Basis(t[k], 0, &b0);
    motion.Basis(t[k], 1, &b1);
    motion.Basis(t[k], 2, &b2);
    JointArray q, v, a;
    for (int j = 0; j < kArmJoints; ++j) q[j] = b0.dot(c[j]), v[j] = b1.dot(c[j]), a[j] = b2.dot(c[j]);
    SetArmState(m, d, arm, q);
    const ArmDynamicsRegressor full = ComputeArmDynamicsRegressor(m, d, arm, v, a);
    Eigen::VectorXd& sum = bin_sum[bins.Bin(t[k])];
    for (int j = 0; j < kArmJoints; ++j) {
      for (int i = 0; i < base.size(); ++i) sum[j * base.size() + i] += full(j, base.kept[i]);
      sum[kArmJoints * base.size() + j] += torques[k][j];
    }
  }
  // the same low-pass through every binned signal
  const int n = filter.size();
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(n, n), rhs = Eigen::MatrixXd::Zero(n, columns);
  Eigen::VectorXd basis(n);
  for (int b = 0; b < bins.bins(); ++b) {
    if (bins.count(b) == 0) continue;
    filter.Basis(bins.mean_phase(b), 0, &basis);
    gram.selfadjointView<Eigen::Lower>().rankUpdate(basis);
    rhs += basis * (bin_sum[b] / bins.count(b)).transpose();
  }
  const Eigen::MatrixXd coefficients = gram.selfadjointView<Eigen::Lower>().ldlt().solve(rhs);
  FilteredWindow out;
  out.raw = static_cast<int>(t.size());
  out.y.resize(kArmJoints * s.points_per_period, base.size());
  out.tau.resize(kArmJoints * s.points_per_period);
  for (int p = 0; p < s.points_per_period; ++p) {
    filter.Basis(log.period * p / s.points_per_period, 0, &basis);
    const Eigen::VectorXd value = coefficients.transpose() * basis;
    for (int j = 0; j < kArmJoints; ++j) {
      out.y.row(kArmJoints * p + j) = value.segment(j * base.size(), base.size()).transpose();
      out.tau[kArmJoints * p + j] = value[kArmJoints * base.size() + j];
    }
  }
  return out;
}

// Per joint, the variance of the measured torque the predicted one explains, and the error's RMS.
void Explained(const Eigen::VectorXd& measured, const Eigen::VectorXd& predicted, JointArray* explained, JointArray* rms) {
  const int n = static_cast<int>(measured.size()) / kArmJoints;
  for (int j = 0; j < kArmJoints; ++j) {
    double mean = 0, var = 0, err = 0;
    for (int p = 0; p < n; ++p) mean += measured[kArmJoints * p + j] / n;
    for (int p = 0; p < n; ++p) {
      const double e = measured[kArmJoints * p + j] - predicted[kArmJoints * p + j];
      var += (measured[kArmJoints * p + j] - mean) * (measured[kArmJoints * p + j] - mean) / n;
      err += e * e / n;
    }
    (*explained)[j] = var > 0 ? 1 - err / var : 0;
    (*rms)[j] = std::sqrt(err);
  }
}

}  // namespace

Eigen::VectorXd BaseParameters::Of(const ArmDynamicsParameters& pi) const {
  Eigen::VectorXd kept_values(size()), dropped_values(dropped.size());
  for (int i = 0; i < size(); ++i) kept_values[i] = pi[kept[i]];
  for (size_t i = 0; i < dropped.size(); ++i) dropped_values[i] = pi[dropped[i]];
  return kept_values + folded * dropped_values;
}

ArmDynamicsParameters BaseParameters::Full(const Eigen::VectorXd& base) const {
  ArmDynamicsParameters pi = ArmDynamicsParameters::Zero();
  for (int i = 0; i < size(); ++i) pi[kept[i]] = base[i];
  return pi;
}

std::string BaseParameters::Definition(int i) const {
  std::string s = ArmDynamicsParameterName(kept[i]);
  for (size_t k = 0; k < dropped.size(); ++k) {
    const double f = folded(i, k);
    if (std::abs(f) < 1e-9) continue;
    char buffer[64];
    if (std::abs(f - 1) < 1e-9) {
      std::snprintf(buffer, sizeof buffer, " + %s", ArmDynamicsParameterName(dropped[k]).c_str());
    } else if (std::abs(f + 1) < 1e-9) {
      std::snprintf(buffer, sizeof buffer, " - %s", ArmDynamicsParameterName(dropped[k]).c_str());
    } else {
      std::snprintf(buffer, sizeof buffer, " %s %.6g %s", f < 0 ? "-" : "+", std::abs(f), ArmDynamicsParameterName(dropped[k]).c_str());
    }
    s += buffer;
  }
  return s;
}

BaseParameters FindBaseParameters(const mjModel* m, const ModelArm& arm, unsigned seed) {
  DataPtr d = MakeData(m);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  constexpr int kStates = 120;
  Eigen::MatrixXd y(3 * kStates, kArmDynamicsParameters);
  for (int s = 0; s < kStates; ++s) {
    JointArray q, v, a;
    for (int j = 0; j < kArmJoints; ++j) {
      const int joint = arm.joint[j];
      const double lo = m->jnt_range[2 * joint], hi = m->jnt_range[2 * joint + 1];
      q[j] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * unit(rng);
      v[j] = 2 * unit(rng);
      a[j] = 20 * unit(rng);
    }
    SetArmState(m, d.get(), arm, q);
    y.middleRows<3>(3 * s) = ComputeArmDynamicsRegressor(m, d.get(), arm, v, a);
  }
  // Gram-Schmidt in the order tried, each column scaled to unit norm first
  BaseParameters base;
  std::vector<Eigen::VectorXd> basis;
  for (int k : TryOrder()) {
    const double norm = y.col(k).norm();
    if (norm < 1e-12) {
      base.dropped.push_back(k);
      continue;
    }
    Eigen::VectorXd r = y.col(k) / norm;
    for (int pass = 0; pass < 2; ++pass) {
      for (const Eigen::VectorXd& e : basis) r -= e.dot(r) * e;
    }
    if (r.norm() > 1e-7) {
      basis.push_back(r.normalized());
      base.kept.push_back(k);
    } else {
      base.dropped.push_back(k);
    }
  }
  Eigen::MatrixXd kept(y.rows(), base.size()), dropped(y.rows(), base.dropped.size());
  for (int i = 0; i < base.size(); ++i) kept.col(i) = y.col(base.kept[i]);
  for (size_t i = 0; i < base.dropped.size(); ++i) dropped.col(i) = y.col(base.dropped[i]);
  base.folded = kept.colPivHouseholderQr().solve(dropped);
  // (exact multiples: clean the solver's rounding)
  for (int r = 0; r < base.folded.rows(); ++r) {
    for (int c = 0; c < base.folded.cols(); ++c) {
      if (std::abs(base.folded(r, c)) < 1e-9) base.folded(r, c) = 0;
    }
  }
  return base;
}

std::vector<ArmDynamicsFit> FitArmDynamics(const mjModel* planning, const Platform& platform, const ExcitationLog& log,
                                           const std::vector<ArmCalibration>& calibration, const DynamicsFitSettings& s) {
  std::vector<ArmDynamicsFit> fits;
  DataPtr d = MakeData(planning);
  for (const ModelArm& arm : platform.arms()) {
    ArmDynamicsFit f;
    f.name = arm.name;
    f.base = FindBaseParameters(planning, arm);
    const FilteredWindow fit = FilterWindow(planning, d.get(), arm, f.base, log, log.fit, calibration.at(arm.index), s, "fit");
    const FilteredWindow validation =
        FilterWindow(planning, d.get(), arm, f.base, log, log.validation, calibration.at(arm.index), s, "validation");
    f.fit_samples = fit.raw, f.validation_samples = validation.raw;
    // ordinary least squares, then each joint weighted by its residual's spread
    const int n = s.points_per_period;
    Eigen::VectorXd beta = fit.y.colPivHouseholderQr().solve(fit.tau);
    Eigen::VectorXd residual = fit.tau - fit.y * beta;
    Eigen::Vector3d sigma;
    for (int j = 0; j < kArmJoints; ++j) {
      double sum = 0;
      for (int p = 0; p < n; ++p) sum += residual[kArmJoints * p + j] * residual[kArmJoints * p + j];
      sigma[j] = std::max(std::sqrt(sum / n), 1e-12);
    }
    Eigen::VectorXd weight(kArmJoints * n);
    for (int p = 0; p < n; ++p) weight.segment<3>(kArmJoints * p) = sigma.cwiseInverse();
    const Eigen::MatrixXd yw = weight.asDiagonal() * fit.y;
    const Eigen::VectorXd tw = weight.cwiseProduct(fit.tau);
    beta = yw.colPivHouseholderQr().solve(tw);
    residual = tw - yw * beta;
    // the points are the filtered period's: as many independent values as the filter has
    // coefficients per joint, which the covariance counts
    const int independent = kArmJoints * (2 * s.filter_harmonics + 1);
    const double scale = residual.squaredNorm() / n * independent / std::max(1, independent - f.base.size());
    const Eigen::MatrixXd covariance = scale * (yw.transpose() * yw / n * independent).inverse();
    f.value = beta;
    f.std = covariance.diagonal().cwiseMax(0).cwiseSqrt();
    JointArray fit_explained;
    Explained(fit.tau, fit.y * beta, &fit_explained, &f.fit_rms);
    Explained(validation.tau, validation.y * beta, &f.variance_explained, &f.validation_rms);
    fits.push_back(std::move(f));
  }
  return fits;
}

}  // namespace dexmpc
