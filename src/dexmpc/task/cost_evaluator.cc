#include "dexmpc/task/cost_evaluator.h"

#include "dexmpc/core/state.h"

namespace dexmpc {

CostEvaluator::CostEvaluator(const mjModel* m, const Cost& cost, double epsilon)
    : m_(m), cost_(cost), epsilon_(epsilon), d_(MakeData(m)) {
  residuals_.assign(cost.residual_dim(), 0.0);
  C_.assign(m->nsensordata * TangentDim(m), 0.0);
  D_.assign(m->nsensordata * m->nu, 0.0);
}

double CostEvaluator::Value(const double* x, const double* u, bool is_final, double* term_values) {
  SetState(m_, d_.get(), x);
  if (u) {
    mju_copy(d_->ctrl, u, m_->nu);
  } else {
    mju_zero(d_->ctrl, m_->nu);
  }
  mj_forward(m_, d_.get());
  cost_.Residuals(d_->sensordata, d_->ctrl, residuals_.data());
  return is_final ? cost_.FinalValue(residuals_.data(), term_values) : cost_.Value(residuals_.data(), term_values);
}

CostEvaluation CostEvaluator::Evaluate(const double* x, const double* u, bool is_final) {
  const int nx = TangentDim(m_);
  CostEvaluation e;
  e.term_values.setZero(cost_.num_terms());
  e.cx.setZero(nx);
  e.cu.setZero(m_->nu);
  e.cxx.setZero(nx, nx);
  e.cuu.setZero(m_->nu, m_->nu);
  e.cux.setZero(m_->nu, nx);
  e.value = Value(x, u, is_final, e.term_values.data());
  const double time = d_->time;
  mjd_transitionFD(m_, d_.get(), epsilon_, 0, nullptr, nullptr, C_.data(), D_.data());
  d_->time = time;
  cost_.Derivatives(residuals_.data(), C_.data(), D_.data(), nx, !is_final, &workspace_, e.cx, e.cu,
                    e.cxx, e.cuu, e.cux);
  return e;
}

}  // namespace dexmpc
