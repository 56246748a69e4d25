/// \file
/// Box-constrained convex quadratic programs solved by projected Newton (Tassa, Mansard and
/// Todorov 2014, "Control-limited differential dynamic programming").
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace dexmpc {

/// Tuning of BoxQP::Solve. The defaults are those of the paper.
struct BoxQPSettings {
  /// Upper bound on the number of iterations (each takes at most one Newton step).
  int max_iterations = 100;
  /// Stop when the norm of the gradient restricted to the free set is below this.
  double min_gradient = 1e-8;
  /// Stop when a step lowers the objective by less than this times |objective before the step|.
  double min_relative_improvement = 1e-8;
  /// Armijo parameter: a step is accepted when the actual decrease is at least this fraction of
  /// the decrease predicted by the directional derivative.
  double armijo = 0.1;
  /// Factor by which the line search shrinks a rejected step.
  double step_decrease = 0.6;
  /// The line search gives up when the step falls below this.
  double min_step = 1e-22;
};

/// Why BoxQP::Solve stopped. The first two are failures: the returned point is the last iterate,
/// not a minimizer. kMaxLineSearch and kMaxIterations return the best point found so far.
enum class BoxQPStatus {
  /// The Hessian restricted to the free set is not positive definite (or holds NaN).
  kHessianNotPositiveDefinite,
  /// The Newton direction is not a descent direction (severe ill-conditioning).
  kNoDescentDirection,
  /// The line search reached BoxQPSettings::min_step without an acceptable step.
  kMaxLineSearch,
  /// BoxQPSettings::max_iterations were run.
  kMaxIterations,
  /// Converged: the last step improved the objective by a negligible relative amount.
  kSmallImprovement,
  /// Converged: the gradient on the free set is negligible.
  kSmallGradient,
  /// Converged: every coordinate is at a bound with the gradient pushing outward.
  kAllClamped,
};

/// True for the statuses that mean the solver failed (no minimizer, no usable factor).
inline bool IsFailure(BoxQPStatus status) {
  return status == BoxQPStatus::kHessianNotPositiveDefinite ||
         status == BoxQPStatus::kNoDescentDirection;
}

/// Minimizes 0.5 x'Hx + g'x subject to lower <= x <= upper (elementwise; bounds may be
/// +-infinity, lower <= upper, lower == upper fixes a coordinate). H must be symmetric; the
/// objective uses all of H and the factorization its lower triangle. H needs to be positive
/// definite only on the free set (the coordinates not clamped at a bound).
///
/// All memory is taken by Allocate; Solve, the accessors and SolveFree never allocate, as long as
/// the arguments bind to the Eigen::Ref parameters without a temporary (plain matrices, vectors,
/// or blocks/columns with unit inner stride). Not thread-safe: one instance per thread.
class BoxQP {
 public:
  /// Reserves storage for problems of dimension n (n >= 0) and resets the state.
  void Allocate(int n);

  /// Dimension set by Allocate.
  int size() const { return n_; }

  /// Solves the problem; x0 is the warm start and may lie outside the box (it is clamped into
  /// it). All vectors must have size() entries and H must be size() x size(); otherwise
  /// std::invalid_argument is thrown. After return, solution(), the free set and the factor
  /// all describe the returned point (also for kMaxIterations and kSmallImprovement).
  BoxQPStatus Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                    const Eigen::Ref<const Eigen::VectorXd>& g,
                    const Eigen::Ref<const Eigen::VectorXd>& lower,
                    const Eigen::Ref<const Eigen::VectorXd>& upper,
                    const Eigen::Ref<const Eigen::VectorXd>& x0,
                    const BoxQPSettings& settings = {});

  /// The last iterate of Solve (the minimizer unless the status is a failure).
  const Eigen::VectorXd& solution() const { return x_; }
  /// Objective 0.5 x'Hx + g'x at solution().
  double objective() const { return objective_; }
  /// Iterations run by the last Solve.
  int iterations() const { return iterations_; }

  /// True when coordinate i is free at solution(): not at a bound with the gradient pushing
  /// outward. A coordinate at a bound whose gradient points inward (or is zero) is free.
  bool is_free(int i) const { return free_[static_cast<std::size_t>(i)] != 0; }
  int num_free() const { return num_free_; }
  /// Indices of the free coordinates, increasing; num_free() entries.
  std::span<const int> free_indices() const {
    return {free_indices_.data(), static_cast<std::size_t>(num_free_)};
  }
  /// Cholesky factor L (lower triangle; H_ff = L L') of H restricted to the free set, rows and
  /// columns ordered as free_indices(). Valid unless the status is kHessianNotPositiveDefinite.
  Eigen::Block<const Eigen::MatrixXd> free_factor() const {
    return factor_.topLeftCorner(num_free_, num_free_);
  }

  /// Solves H_ff Y_f = B_f column by column: on return out's free rows hold H_ff^{-1} times the
  /// free rows of b, and its clamped rows are zero. b and out are size() x m for any m; out may
  /// be the same matrix as b. Requires a non-failure status from the last Solve. A VectorXd binds
  /// to both parameters.
  void SolveFree(const Eigen::Ref<const Eigen::MatrixXd>& b, Eigen::Ref<Eigen::MatrixXd> out) const;

 private:
  // Writes H x into hx and returns 0.5 x'Hx + g'x.
  static double Evaluate(const Eigen::Ref<const Eigen::MatrixXd>& H,
                         const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::VectorXd& x,
                         Eigen::VectorXd& hx);
  // Recomputes the free set from x_ and gradient_; returns true when it changed.
  bool UpdateFreeSet(const Eigen::Ref<const Eigen::VectorXd>& lower,
                     const Eigen::Ref<const Eigen::VectorXd>& upper);
  // Gathers H_ff into factor_ and factors it; returns false when it is not positive definite.
  bool FactorFreeHessian(const Eigen::Ref<const Eigen::MatrixXd>& H);

  int n_ = 0;
  int num_free_ = 0;
  int iterations_ = 0;
  double objective_ = 0.0;
  Eigen::VectorXd x_;               // current iterate
  Eigen::VectorXd hx_;              // H x_
  Eigen::VectorXd gradient_;        // g + H x_
  Eigen::VectorXd search_;          // Newton direction, zero on clamped coordinates
  Eigen::VectorXd candidate_;       // line-search trial point
  Eigen::VectorXd h_candidate_;     // H candidate_
  Eigen::VectorXd compact_;         // free-set workspace
  Eigen::MatrixXd factor_;          // leading num_free_ block: Cholesky factor of H_ff
  std::vector<std::uint8_t> free_;  // 1 where free
  std::vector<int> free_indices_;   // first num_free_ entries used
};

}  // namespace dexmpc
