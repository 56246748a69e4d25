#include "dexmpc/planners/policy.h"

#include <algorithm>
#include <cmath>

#include "dexmpc/core/state.h"

namespace dexmpc {

void Policy::Allocate(const mjModel* m, int horizon) {
  horizon_ = horizon;
  ns_ = StateDim(m);
  nx_ = TangentDim(m);
  nu_ = m->nu;
  nq_ = m->nq;
  nv_ = m->nv;
  states_.assign((horizon + 1) * ns_, 0.0);
  controls_.assign(horizon * nu_, 0.0);
  gains_.assign(horizon * nu_ * nx_, 0.0);
  contact_forces_.assign(horizon * nv_, 0.0);
  valid_ = false;
}

void Policy::Set(double start_time, double timestep, const double* states, const double* controls,
                 const double* gains, double cost, uint64_t update) {
  start_time_ = start_time;
  timestep_ = timestep;
  std::copy(states, states + states_.size(), states_.begin());
  std::copy(controls, controls + controls_.size(), controls_.begin());
  if (gains) {
    std::copy(gains, gains + gains_.size(), gains_.begin());
  } else {
    std::fill(gains_.begin(), gains_.end(), 0.0);
  }
  std::fill(contact_forces_.begin(), contact_forces_.end(), 0.0);
  cost_ = cost;
  update_ = update;
  valid_ = true;
}

void Policy::SetContactForces(const double* forces) {
  std::copy(forces, forces + contact_forces_.size(), contact_forces_.begin());
}

void Policy::Locate(double t, int last, int* k, double* w) const {
  const double s = (t - start_time_) / timestep_;
  if (!(s > 0)) {
    *k = 0;
    *w = 0;
    return;
  }
  if (s >= last) {
    *k = last;
    *w = 0;
    return;
  }
  *k = static_cast<int>(std::floor(s));
  *w = s - *k;
}

void Policy::Action(const mjModel* m, double t, const double* state, double* ctrl,
                    double* work) const {
  const int k = InterpolateRunning(controls_, nu_, t, ctrl);
  if (state) {
    // feedback on the deviation from the interpolated nominal state
    double* x_nominal = work;
    double* dx = work + ns_;
    InterpolateKnots(states_, ns_, horizon_, t, 0, ns_, x_nominal);
    mj_normalizeQuat(m, x_nominal);
    StateDifference(m, x_nominal, state, dx);
    const double* K = gains_.data() + k * nu_ * nx_;
    for (int i = 0; i < nu_; ++i) {
      double feedback = 0;
      for (int j = 0; j < nx_; ++j) feedback += K[i * nx_ + j] * dx[j];
      ctrl[i] += feedback;
    }
  }
  for (int i = 0; i < nu_; ++i) {
    if (m->actuator_ctrllimited[i]) {
      ctrl[i] = std::clamp(ctrl[i], m->actuator_ctrlrange[2 * i], m->actuator_ctrlrange[2 * i + 1]);
    }
  }
}

void Policy::PlannedContactForce(double t, double* qfrc) const { InterpolateRunning(contact_forces_, nv_, t, qfrc); }

int Policy::InterpolateKnots(const std::vector<double>& values, int width, int last, double t, int first, int count,
                             double* out) const {
  int k;
  double w;
  Locate(t, last, &k, &w);
  const double* v0 = values.data() + k * width + first;
  const double* v1 = values.data() + std::min(k + 1, last) * width + first;
  for (int i = 0; i < count; ++i) out[i] = (1 - w) * v0[i] + w * v1[i];
  return k;
}

int Policy::InterpolateRunning(const std::vector<double>& values, int width, double t, double* out) const {
  return InterpolateKnots(values, width, horizon_ - 1, t, 0, width, out);
}

void Policy::PlannedState(const mjModel* m, double t, double* qpos, double* qvel) const {
  InterpolateKnots(states_, ns_, horizon_, t, 0, nq_, qpos);
  mj_normalizeQuat(m, qpos);
  InterpolateKnots(states_, ns_, horizon_, t, nq_, nv_, qvel);
}

void ShiftKnotsEarlier(double* values, int knots, int width, int shift) {
  if (shift <= 0) return;
  for (int t = 0; t < knots; ++t) {
    const int from = std::min(t + shift, knots - 1);
    std::copy_n(values + static_cast<size_t>(from) * width, width, values + static_cast<size_t>(t) * width);
  }
}

}  // namespace dexmpc
