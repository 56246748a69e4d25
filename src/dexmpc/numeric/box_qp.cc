#include "dexmpc/numeric/box_qp.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "dexmpc/numeric/cholesky.h"

namespace dexmpc {

void BoxQP::Allocate(int n) {
  if (n < 0) throw std::invalid_argument("BoxQP::Allocate: negative dimension");
  n_ = n;
  num_free_ = 0;
  iterations_ = 0;
  objective_ = 0.0;
  x_.setZero(n);
  hx_.setZero(n);
  gradient_.setZero(n);
  search_.setZero(n);
  candidate_.setZero(n);
  h_candidate_.setZero(n);
  compact_.setZero(n);
  factor_.setZero(n, n);
  free_.assign(static_cast<std::size_t>(n), 1);
  free_indices_.assign(static_cast<std::size_t>(n), 0);
}

double BoxQP::Evaluate(const Eigen::Ref<const Eigen::MatrixXd>& H,
                       const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::VectorXd& x,
                       Eigen::VectorXd& hx) {
  hx.noalias() = H * x;
  return g.dot(x) + 0.5 * x.dot(hx);
}

bool BoxQP::UpdateFreeSet(const Eigen::Ref<const Eigen::VectorXd>& lower,
                          const Eigen::Ref<const Eigen::VectorXd>& upper) {
  bool changed = false;
  int count = 0;
  for (int i = 0; i < n_; ++i) {
    // clamped: sitting on a bound with the descent direction pointing out of the box
    const bool clamped =
        (x_(i) == lower(i) && gradient_(i) > 0.0) || (x_(i) == upper(i) && gradient_(i) < 0.0);
    const std::uint8_t is_free = clamped ? 0 : 1;
    std::uint8_t& stored = free_[static_cast<std::size_t>(i)];
    if (stored != is_free) changed = true;
    stored = is_free;
    if (is_free) free_indices_[static_cast<std::size_t>(count++)] = i;
  }
  num_free_ = count;
  return changed;
}

bool BoxQP::FactorFreeHessian(const Eigen::Ref<const Eigen::MatrixXd>& H) {
  // gather the lower triangle of H_ff (free indices are increasing, so it comes from H's lower
  // triangle)
  for (int j = 0; j < num_free_; ++j) {
    const int col = free_indices_[static_cast<std::size_t>(j)];
    for (int i = j; i < num_free_; ++i) {
      factor_(i, j) = H(free_indices_[static_cast<std::size_t>(i)], col);
    }
  }
  return CholeskyFactorInPlace(factor_.topLeftCorner(num_free_, num_free_));
}

BoxQPStatus BoxQP::Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                         const Eigen::Ref<const Eigen::VectorXd>& g,
                         const Eigen::Ref<const Eigen::VectorXd>& lower,
                         const Eigen::Ref<const Eigen::VectorXd>& upper,
                         const Eigen::Ref<const Eigen::VectorXd>& x0,
                         const BoxQPSettings& settings) {
  if (H.rows() != n_ || H.cols() != n_ || g.size() != n_ || lower.size() != n_ ||
      upper.size() != n_ || x0.size() != n_) {
    throw std::invalid_argument("BoxQP::Solve: dimensions differ from Allocate");
  }

  // start from the warm start projected onto the box
  x_ = x0.cwiseMax(lower).cwiseMin(upper);
  objective_ = Evaluate(H, g, x_, hx_);
  iterations_ = 0;

  BoxQPStatus status = BoxQPStatus::kMaxIterations;
  bool factor_valid = false;
  while (iterations_ < settings.max_iterations) {
    ++iterations_;
    gradient_ = g + hx_;
    const bool changed = UpdateFreeSet(lower, upper);
    if (num_free_ == 0) {
      status = BoxQPStatus::kAllClamped;
      break;
    }

    // refactor only when the free set moved
    if (changed || !factor_valid) {
      if (!FactorFreeHessian(H)) {
        status = BoxQPStatus::kHessianNotPositiveDefinite;
        break;
      }
      factor_valid = true;
    }

    // gradient on the free set, gathered; stop when it is negligible
    auto free_gradient = compact_.head(num_free_);
    for (int j = 0; j < num_free_; ++j) {
      free_gradient(j) = gradient_(free_indices_[static_cast<std::size_t>(j)]);
    }
    if (free_gradient.norm() < settings.min_gradient) {
      status = BoxQPStatus::kSmallGradient;
      break;
    }

    // Newton step on the free set: -H_ff^{-1} grad_f, which is the same as moving x_f to the
    // minimizer of the objective with the clamped coordinates held fixed
    CholeskySolveInPlace(free_factor(), free_gradient);
    search_.setZero();
    for (int j = 0; j < num_free_; ++j) {
      search_(free_indices_[static_cast<std::size_t>(j)]) = -free_gradient(j);
    }
    const double slope = search_.dot(gradient_);
    if (!(slope < 0.0)) {
      status = BoxQPStatus::kNoDescentDirection;
      break;
    }

    // projected backtracking line search with the Armijo test
    double step = 1.0;
    double candidate_objective = 0.0;
    bool accepted = false;
    while (true) {
      candidate_ = (x_ + step * search_).cwiseMax(lower).cwiseMin(upper);
      candidate_objective = Evaluate(H, g, candidate_, h_candidate_);
      if ((candidate_objective - objective_) / (step * slope) >= settings.armijo) {
        accepted = true;
        break;
      }
      step *= settings.step_decrease;
      if (step < settings.min_step) break;
    }
    if (!accepted) {
      status = BoxQPStatus::kMaxLineSearch;
      break;
    }

    // accept the step (swaps exchange buffers, no copy)
    const double previous_objective = objective_;
    x_.swap(candidate_);
    hx_.swap(h_candidate_);
    objective_ = candidate_objective;
    if (previous_objective - objective_ <
        settings.min_relative_improvement * std::abs(previous_objective)) {
      status = BoxQPStatus::kSmallImprovement;
      break;
    }
  }

  // the loop may end right after a step: bring the free set and factor up to the returned point
  if (status == BoxQPStatus::kMaxIterations || status == BoxQPStatus::kSmallImprovement) {
    gradient_ = g + hx_;
    const bool changed = UpdateFreeSet(lower, upper);
    if (num_free_ > 0 && (changed || !factor_valid) && !FactorFreeHessian(H)) {
      status = BoxQPStatus::kHessianNotPositiveDefinite;
    }
  }
  return status;
}

void BoxQP::SolveFree(const Eigen::Ref<const Eigen::MatrixXd>& b,
                      Eigen::Ref<Eigen::MatrixXd> out) const {
  if (b.rows() != n_ || out.rows() != n_ || out.cols() != b.cols()) {
    throw std::invalid_argument("BoxQP::SolveFree: dimensions differ");
  }
  if (out.data() != b.data()) out = b;
  const auto factor = free_factor();
  for (Eigen::Index c = 0; c < out.cols(); ++c) {
    auto column = out.col(c);
    // gather the free rows to the top, in place (free_indices_[j] >= j)
    for (int j = 0; j < num_free_; ++j) {
      column(j) = column(free_indices_[static_cast<std::size_t>(j)]);
    }
    CholeskySolveInPlace(factor, column.head(num_free_));
    // scatter back from the bottom up so no unread entry is overwritten, then zero the clamped
    for (int j = num_free_ - 1; j >= 0; --j) {
      column(free_indices_[static_cast<std::size_t>(j)]) = column(j);
    }
    for (int i = 0; i < n_; ++i) {
      if (!free_[static_cast<std::size_t>(i)]) column(i) = 0.0;
    }
  }
}

}  // namespace dexmpc
