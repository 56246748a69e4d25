#include "dexmpc/numeric/cholesky.h"

#include <cmath>

namespace dexmpc {

bool CholeskyFactorInPlace(Eigen::Ref<Eigen::MatrixXd> matrix) {
  const Eigen::Index n = matrix.rows();
  // left-looking, column by column: every update touches a contiguous column segment
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index below = n - j;
    for (Eigen::Index k = 0; k < j; ++k) {
      matrix.col(j).tail(below) -= matrix(j, k) * matrix.col(k).tail(below);
    }
    const double pivot = matrix(j, j);
    // the negated test also rejects NaN
    if (!(pivot > 0.0)) return false;
    const double diagonal = std::sqrt(pivot);
    matrix(j, j) = diagonal;
    matrix.col(j).tail(below - 1) /= diagonal;
  }
  return true;
}

void CholeskySolveInPlace(const Eigen::Ref<const Eigen::MatrixXd>& factor,
                          Eigen::Ref<Eigen::VectorXd> x) {
  const Eigen::Index n = x.size();
  // forward substitution L y = b, column oriented
  for (Eigen::Index j = 0; j < n; ++j) {
    x(j) /= factor(j, j);
    x.tail(n - j - 1) -= x(j) * factor.col(j).tail(n - j - 1);
  }
  // back substitution L' x = y: row j of L' is column j of L
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    x(j) = (x(j) - factor.col(j).tail(n - j - 1).dot(x.tail(n - j - 1))) / factor(j, j);
  }
}

}  // namespace dexmpc
