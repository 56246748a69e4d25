#include "dexmpc/planners/ilqg/backward_pass.h"

#include <stdexcept>

namespace dexmpc {
namespace {

// Replaces a square matrix by its symmetric part, in place.
void Symmetrize(Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = j + 1; i < m.rows(); ++i) {
      const double mean = 0.5 * (m(i, j) + m(j, i));
      m(i, j) = mean;
      m(j, i) = mean;
    }
  }
}

bool HasSize(const Eigen::MatrixXd& m, int rows, int cols) {
  return m.rows() == rows && m.cols() == cols;
}

}  // namespace

void KnotDerivatives::Allocate(int nx, int nu) {
  A.setZero(nx, nx);
  B.setZero(nx, nu);
  cx.setZero(nx);
  cu.setZero(nu);
  cxx.setZero(nx, nx);
  cuu.setZero(nu, nu);
  cux.setZero(nu, nx);
}

void BackwardPass::Allocate(int nx, int nu, int horizon) {
  if (nx < 0 || nu < 0 || horizon < 0) {
    throw std::invalid_argument("BackwardPass::Allocate: negative dimension");
  }
  nx_ = nx;
  nu_ = nu;
  horizon_ = horizon;
  failed_knot_ = -1;
  num_clamped_ = 0;
  dv1_ = 0.0;
  dv2_ = 0.0;
  const auto knots = static_cast<std::size_t>(horizon);
  feedforward_.assign(knots, Eigen::VectorXd::Zero(nu));
  feedback_.assign(knots, Eigen::MatrixXd::Zero(nu, nx));
  value_gradient_.assign(knots + 1, Eigen::VectorXd::Zero(nx));
  value_hessian_.assign(knots + 1, Eigen::MatrixXd::Zero(nx, nx));
  qx_.setZero(nx);
  qu_.setZero(nu);
  qxx_.setZero(nx, nx);
  quu_.setZero(nu, nu);
  qux_.setZero(nu, nx);
  quu_reg_.setZero(nu, nu);
  qux_reg_.setZero(nu, nx);
  at_vxx_.setZero(nx, nx);
  bt_vxx_.setZero(nu, nx);
  du_lower_.setZero(nu);
  du_upper_.setZero(nu);
  quu_k_.setZero(nu);
  quu_k_plus_qu_.setZero(nu);
  quu_gain_plus_qux_.setZero(nu, nx);
  box_qp_.Allocate(nu);
}

bool BackwardPass::Compute(std::span<const KnotDerivatives> knots,
                           std::span<const Eigen::VectorXd> u_nominal,
                           const Eigen::Ref<const Eigen::VectorXd>& lower,
                           const Eigen::Ref<const Eigen::VectorXd>& upper, double mu,
                           const BoxQPSettings& qp_settings) {
  // check every size up front so the loop below can trust them
  const auto n = static_cast<std::size_t>(horizon_);
  if (knots.size() != n + 1 || u_nominal.size() != n || lower.size() != nu_ ||
      upper.size() != nu_) {
    throw std::invalid_argument("BackwardPass::Compute: wrong number of knots or bound size");
  }
  if (!(mu >= 0.0)) throw std::invalid_argument("BackwardPass::Compute: mu must be >= 0");
  for (std::size_t t = 0; t < n; ++t) {
    const KnotDerivatives& d = knots[t];
    if (!HasSize(d.A, nx_, nx_) || !HasSize(d.B, nx_, nu_) || d.cx.size() != nx_ ||
        d.cu.size() != nu_ || !HasSize(d.cxx, nx_, nx_) || !HasSize(d.cuu, nu_, nu_) ||
        !HasSize(d.cux, nu_, nx_) || u_nominal[t].size() != nu_) {
      throw std::invalid_argument("BackwardPass::Compute: knot derivatives of the wrong size");
    }
  }
  if (knots[n].cx.size() != nx_ || !HasSize(knots[n].cxx, nx_, nx_)) {
    throw std::invalid_argument("BackwardPass::Compute: final cost of the wrong size");
  }

  failed_knot_ = -1;
  num_clamped_ = 0;
  dv1_ = 0.0;
  dv2_ = 0.0;

  // the value at the final knot is the final cost
  value_gradient_[n] = knots[n].cx;
  value_hessian_[n] = knots[n].cxx;
  Symmetrize(value_hessian_[n]);

  for (int t = horizon_ - 1; t >= 0; --t) {
    const auto i = static_cast<std::size_t>(t);
    const KnotDerivatives& d = knots[i];
    const Eigen::VectorXd& vx = value_gradient_[i + 1];
    const Eigen::MatrixXd& vxx = value_hessian_[i + 1];

    // expansion of the Q function
    qx_ = d.cx;
    qx_.noalias() += d.A.transpose() * vx;
    qu_ = d.cu;
    qu_.noalias() += d.B.transpose() * vx;
    at_vxx_.noalias() = d.A.transpose() * vxx;
    qxx_ = d.cxx;
    qxx_.noalias() += at_vxx_ * d.A;
    bt_vxx_.noalias() = d.B.transpose() * vxx;
    quu_ = d.cuu;
    quu_.noalias() += bt_vxx_ * d.B;
    Symmetrize(quu_);
    qux_ = d.cux;
    qux_.noalias() += bt_vxx_ * d.A;

    // regularized terms, as if Vxx + mu I replaced Vxx
    quu_reg_ = quu_;
    qux_reg_ = qux_;
    if (mu > 0.0) {
      quu_reg_.noalias() += mu * (d.B.transpose() * d.B);
      Symmetrize(quu_reg_);
      qux_reg_.noalias() += mu * (d.B.transpose() * d.A);
    }

    // feedforward: the box QP on the control deviation, warm-started from the knot above
    du_lower_ = lower - u_nominal[i];
    du_upper_ = upper - u_nominal[i];
    const Eigen::VectorXd& warm_start = feedforward_[t + 1 < horizon_ ? i + 1 : i];
    const BoxQPStatus status =
        box_qp_.Solve(quu_reg_, qu_, du_lower_, du_upper_, warm_start, qp_settings);
    if (IsFailure(status)) {
      failed_knot_ = t;
      return false;
    }
    Eigen::VectorXd& k = feedforward_[i];
    Eigen::MatrixXd& gain = feedback_[i];
    k = box_qp_.solution();
    num_clamped_ += nu_ - box_qp_.num_free();

    // feedback: -Quu~_ff^{-1} Qux~_f on the free rows, zero on the clamped rows
    box_qp_.SolveFree(qux_reg_, gain);
    gain *= -1.0;

    // expected change and value update with the unregularized terms
    quu_k_.noalias() = quu_ * k;
    dv1_ += k.dot(qu_);
    dv2_ += 0.5 * k.dot(quu_k_);

    Eigen::VectorXd& vx_t = value_gradient_[i];
    quu_k_plus_qu_ = quu_k_ + qu_;
    vx_t = qx_;
    vx_t.noalias() += gain.transpose() * quu_k_plus_qu_;
    vx_t.noalias() += qux_.transpose() * k;

    Eigen::MatrixXd& vxx_t = value_hessian_[i];
    quu_gain_plus_qux_ = qux_;
    quu_gain_plus_qux_.noalias() += quu_ * gain;
    vxx_t = qxx_;
    vxx_t.noalias() += gain.transpose() * quu_gain_plus_qux_;
    vxx_t.noalias() += qux_.transpose() * gain;
    Symmetrize(vxx_t);
  }
  return true;
}

}  // namespace dexmpc
