/// \file
/// Dense Cholesky factorization and solve on caller-owned storage, without heap allocation.
#pragma once

#include <Eigen/Core>

namespace dexmpc {

/// Factors the symmetric positive-definite matrix A held in the lower triangle of `matrix` as
/// A = L L', writing L (lower triangular) over that lower triangle. The strict upper triangle is
/// neither read nor written. Returns false when a pivot is not positive (or is NaN), that is when
/// A is not numerically positive definite; `matrix` is then partly overwritten. Works on any
/// square block (e.g. the top-left corner of a larger preallocated matrix) and never allocates.
bool CholeskyFactorInPlace(Eigen::Ref<Eigen::MatrixXd> matrix);

/// Solves L L' x = b in place: `x` holds b on entry and the solution on return. `factor` is the
/// output of CholeskyFactorInPlace (only its lower triangle is read) and must have x.size() rows.
void CholeskySolveInPlace(const Eigen::Ref<const Eigen::MatrixXd>& factor,
                          Eigen::Ref<Eigen::VectorXd> x);

}  // namespace dexmpc
