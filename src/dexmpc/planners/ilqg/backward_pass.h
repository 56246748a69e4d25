/// \file
/// The iLQG backward pass with control limits (Tassa, Mansard and Todorov 2014) and
/// regularization on the value Hessian (Tassa, Erez and Todorov 2012).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "dexmpc/numeric/box_qp.h"

namespace dexmpc {

/// Derivatives at one knot of the nominal trajectory, in tangent coordinates: the linearized
/// dynamics dx' = A dx + B du and the second-order expansion of the running cost
/// l = cx'dx + cu'du + 0.5 dx'cxx dx + 0.5 du'cuu du + du'cux dx. At the final knot only cx and
/// cxx (the final cost) are read. nx is the tangent state dimension, nu the control dimension.
struct KnotDerivatives {
  Eigen::MatrixXd A;    ///< nx x nx
  Eigen::MatrixXd B;    ///< nx x nu
  Eigen::VectorXd cx;   ///< nx
  Eigen::VectorXd cu;   ///< nu
  Eigen::MatrixXd cxx;  ///< nx x nx, symmetric
  Eigen::MatrixXd cuu;  ///< nu x nu, symmetric
  Eigen::MatrixXd cux;  ///< nu x nx

  /// Sizes every member and sets it to zero.
  void Allocate(int nx, int nu);
};

/// Computes the locally optimal affine policy du_t = k_t + K_t dx_t over a horizon of N knots
/// t = 0..N-1 (plus the final knot N), with u_t + k_t kept inside [lower, upper].
///
/// At each knot, from the value expansion (Vx, Vxx) of knot t+1:
/// ```
///   Qx = cx + A'Vx, Qu = cu + B'Vx, Qxx = cxx + A'Vxx A, Quu = cuu + B'Vxx B, Qux = cux + B'Vxx A,
/// ```
/// and their regularized forms Quu~ = Quu + mu B'B, Qux~ = Qux + mu B'A (that is, Vxx + mu I in
/// place of Vxx). k_t minimizes 0.5 du'Quu~ du + Qu'du over lower - u_t <= du <= upper - u_t
/// (BoxQP); K_t = -Quu~_ff^{-1} Qux~_f on the free rows and 0 on the clamped rows. The value update
/// uses the unregularized terms (it is exact for any k, K):
/// ```
///   Vx = Qx + K'Quu k + K'Qu + Qux'k,  Vxx = Qxx + K'Quu K + K'Qux + Qux'K (then symmetrized),
/// ```
/// and the expected cost change of the step alpha is alpha dv1 + alpha^2 dv2, with
/// dv1 = sum_t k_t'Qu and dv2 = sum_t 0.5 k_t'Quu k_t.
///
/// The box QP at knot t is warm-started with k_{t+1} of the same pass; the last knot N-1 uses
/// the k_{N-1} of the previous Compute (zero after Allocate).
///
/// All memory is taken by Allocate; Compute does no heap allocation, provided lower and upper
/// are plain vectors (an expression such as -upper would make Eigen::Ref build a heap
/// temporary). Not thread-safe.
class BackwardPass {
 public:
  /// Sizes the pass for nx >= 0 states, nu >= 0 controls and horizon >= 0 knots, zeroing the
  /// gains and the value expansions.
  void Allocate(int nx, int nu, int horizon);

  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int horizon() const { return horizon_; }

  /// Runs the pass. knots has horizon + 1 entries (the last holds the final cost cx, cxx),
  /// u_nominal has horizon entries of size nu; lower and upper are the control bounds (size nu,
  /// may be +-infinity, lower <= upper) and mu >= 0 the regularization. Returns false when the
  /// box QP at some knot reports Quu~ (on its free set) not positive definite, or so
  /// ill-conditioned that Newton's direction is not a descent direction: failed_knot() then
  /// names the knot, the gains and values at knots above it are those of this pass and the rest
  /// are stale. The caller raises mu and retries. Throws std::invalid_argument on wrong sizes or
  /// a negative mu.
  bool Compute(std::span<const KnotDerivatives> knots, std::span<const Eigen::VectorXd> u_nominal,
               const Eigen::Ref<const Eigen::VectorXd>& lower,
               const Eigen::Ref<const Eigen::VectorXd>& upper, double mu,
               const BoxQPSettings& qp_settings = {});

  /// Knot at which the last Compute failed, or -1 when it succeeded.
  int failed_knot() const { return failed_knot_; }

  /// Feedforward terms k_t (size nu), horizon entries.
  const std::vector<Eigen::VectorXd>& feedforward() const { return feedforward_; }
  /// Feedback gains K_t (nu x nx), horizon entries.
  const std::vector<Eigen::MatrixXd>& feedback() const { return feedback_; }
  /// Gradient Vx and Hessian Vxx of the value at knot t = 0..horizon.
  const Eigen::VectorXd& value_gradient(int t) const {
    return value_gradient_[static_cast<std::size_t>(t)];
  }
  const Eigen::MatrixXd& value_hessian(int t) const {
    return value_hessian_[static_cast<std::size_t>(t)];
  }
  /// Expected-change terms: sum_t k_t'Qu and sum_t 0.5 k_t'Quu k_t.
  double dv1() const { return dv1_; }
  double dv2() const { return dv2_; }
  /// Expected cost reduction of the step alpha, -(alpha dv1 + alpha^2 dv2); positive when the
  /// policy is predicted to lower the cost.
  double ExpectedReduction(double alpha) const { return -(alpha * dv1_ + alpha * alpha * dv2_); }
  /// Number of control components clamped at a bound, summed over the knots of the last pass.
  int num_clamped() const { return num_clamped_; }

 private:
  int nx_ = 0;
  int nu_ = 0;
  int horizon_ = 0;
  int failed_knot_ = -1;
  int num_clamped_ = 0;
  double dv1_ = 0.0;
  double dv2_ = 0.0;

  std::vector<Eigen::VectorXd> feedforward_;
  std::vector<Eigen::MatrixXd> feedback_;
  std::vector<Eigen::VectorXd> value_gradient_;
  std::vector<Eigen::MatrixXd> value_hessian_;

  // per-knot workspace
  Eigen::VectorXd qx_, qu_;
  Eigen::MatrixXd qxx_, quu_, qux_, quu_reg_, qux_reg_;
  Eigen::MatrixXd at_vxx_;  // A'Vxx, nx x nx
  Eigen::MatrixXd bt_vxx_;  // B'Vxx, nu x nx
  Eigen::VectorXd du_lower_, du_upper_;
  Eigen::VectorXd quu_k_;              // Quu k
  Eigen::VectorXd quu_k_plus_qu_;      // Quu k + Qu
  Eigen::MatrixXd quu_gain_plus_qux_;  // Quu K + Qux, nu x nx
  BoxQP box_qp_;
};

}  // namespace dexmpc
