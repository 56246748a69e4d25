/// \file
/// The cost of one state and control, with its gradient and Gauss-Newton Hessian.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "dexmpc/core/model.h"
#include "dexmpc/task/cost.h"

namespace dexmpc {

struct CostEvaluation {
  double value = 0;
  Eigen::VectorXd term_values;  ///< one per term
  Eigen::VectorXd cx, cu;       ///< gradient in the tangent space of the state, and in the controls
  Eigen::MatrixXd cxx, cuu, cux;
};

/// Evaluates a task's cost on a model at given states and controls. Sensor Jacobians come from
/// mjd_transitionFD (forward differences, eps). Owns its own mjData; not thread-safe.
class CostEvaluator {
 public:
  CostEvaluator(const mjModel* m, const Cost& cost, double epsilon = 1e-6);

  /// x: StateDim values; u: nu values or null (zero controls). With is_final, control terms are
  /// left out. The mocap poses (targets) are those in data(): the model's until changed there.
  CostEvaluation Evaluate(const double* x, const double* u, bool is_final = false);

  /// The value only (mj_forward, no derivatives); each term's value into term_values if not null.
  double Value(const double* x, const double* u, bool is_final = false, double* term_values = nullptr);

  mjData* data() { return d_.get(); }

 private:
  const mjModel* m_;
  const Cost& cost_;
  double epsilon_;
  DataPtr d_;
  std::vector<double> residuals_, C_, D_;
  CostWorkspace workspace_;
};

}  // namespace dexmpc
