#include "dexmpc/planners/ilqg/ilqg_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dexmpc/core/sphere_cylinder_collision.h"
#include "dexmpc/core/state.h"
#include "dexmpc/core/timer.h"
#include "dexmpc/planners/ilqg/rollout.h"

namespace dexmpc {

IlqgPlanner::IlqgPlanner(const Task& task, const IlqgSettings& settings, int threads)
    : model_(CopyModel(task.model.get())),
      cost_(task.cost),
      settings_(settings),
      pool_(std::max(1, threads)) {
  mjModel* m = model_.get();
  if (settings_.timestep > 0) m->opt.timestep = settings_.timestep;
  if (settings_.mpr_tolerance > 0) m->opt.mpr_tolerance = settings_.mpr_tolerance;
  // the worker models below are copies of this one, with its collider
  if (settings_.analytic_sphere_cylinder) SetSphereCylinderCollider(m, SphereCylinderCollider::kAnalytic);
  const int n = settings_.horizon;
  const int nx = TangentDim(m);
  for (int w = 0; w < pool_.size(); ++w) {
    worker_models_.push_back(CopyModel(m));
    data_.push_back(MakeData(m));
    knot_work_.emplace_back();
    knot_work_.back().Allocate(m);
  }
  state_.Allocate(m);
  warmstart0_.assign(m->nv, 0.0);
  last_policy_.Allocate(m, n);
  for (int w = 0; w < pool_.size(); ++w) policy_work_.emplace_back(last_policy_.WorkSize(), 0.0);
  nominal_ = std::make_unique<Trajectory>();
  nominal_->Allocate(m, cost_, n);
  // step sizes alpha = 10^linspace(0, min_exponent, steps)
  const int steps = settings_.line_search_steps;
  for (int i = 0; i < steps; ++i) {
    const double e = steps == 1 ? 0.0 : settings_.line_search_min_exponent * i / (steps - 1);
    alphas_.push_back(std::pow(10.0, e));
    candidates_.push_back(std::make_unique<Trajectory>());
    candidates_.back()->Allocate(m, cost_, n);
  }
  knots_.resize(n + 1);
  differentiated_ = DifferentiatedKnots(n, settings_.derivative_skip);
  for (KnotDerivatives& k : knots_) k.Allocate(nx, m->nu);
  u_nominal_.assign(n, Eigen::VectorXd::Zero(m->nu));
  lower_.setConstant(m->nu, -std::numeric_limits<double>::infinity());
  upper_.setConstant(m->nu, std::numeric_limits<double>::infinity());
  for (int i = 0; i < m->nu; ++i) {
    if (m->actuator_ctrllimited[i]) {
      lower_[i] = m->actuator_ctrlrange[2 * i];
      upper_[i] = m->actuator_ctrlrange[2 * i + 1];
    }
  }
  backward_.Allocate(nx, m->nu, n);
  if (const ModelObject* object = task.platform.object()) {
    object_body_ = object->body;
    object_mass0_ = m->body_mass[object_body_];
    mju_copy3(object_inertia0_, m->body_inertia + 3 * object_body_);
    object_radius_ = object->radius;
  }
  gains_.assign(n * m->nu * nx, 0.0);
  mu_ = settings_.regularization_init;
}

IlqgPlanner::~IlqgPlanner() = default;

void IlqgPlanner::SetState(const PlannerState& state) {
  state.CopyTo(&state_);  // (every rollout and derivative job puts the mocap bodies in its data)
  has_state_ = true;
}

void IlqgPlanner::SetObjectParameters(const ObjectParameters& object) {
  // the identified mass of the object, in every model copy (the inertia keeps its shape)
  if (object_body_ >= 0 && object_mass0_ > 0 && std::isfinite(object.mass) && object.mass > 0 &&
      object.mass != model_->body_mass[object_body_]) {
    const double scale = object.mass / object_mass0_;
    const auto set_mass = [&](mjModel* model) {
      model->body_mass[object_body_] = object.mass;
      for (int k = 0; k < 3; ++k) model->body_inertia[3 * object_body_ + k] = scale * object_inertia0_[k];
    };
    set_mass(model_.get());
    for (ModelPtr& model : worker_models_) set_mass(model.get());
  }
  const double change = object.radius_change;
  if (object_radius_ && std::isfinite(change) && change != object_radius_change_ &&
      object_radius_->smallest_radius() + change > kMinObjectRadius) {
    object_radius_->Apply(model_.get(), change);
    for (ModelPtr& model : worker_models_) object_radius_->Apply(model.get(), change);
    object_radius_change_ = change;
  }
}

void IlqgPlanner::Reset() {
  has_plan_ = false;
  mu_ = settings_.regularization_init;
  mu_factor_ = 1;
  std::fill(warmstart0_.begin(), warmstart0_.end(), 0.0);
}

void IlqgPlanner::WarmStart(int worker, std::atomic<int>* knots_done) {
  const mjModel* m = worker_models_[worker].get();
  mjData* d = data_[worker].get();
  double* work = policy_work_[worker].data();
  const double t0 = state_.time;
  const double dt = m->opt.timestep;
  // the last plan, shifted to the new start time, with its feedback from the new state
  Rollout(m, d, cost_, state_, t0, state_.state.data(), RolloutWarmStart{.first = warmstart0_.data()},
          [&](int t, const double* x, double* u) {
            knots_done->store(t, std::memory_order_release);  // knots before t are complete
            knots_done->notify_all();
            if (has_plan_) {
              last_policy_.Action(m, t0 + t * dt, settings_.feedback_scale > 0 ? x : nullptr, u, work);
            } else {
              mju_zero(u, m->nu);
            }
          },
          nominal_.get());
  // the warm start of the solver at the next plan's first knot, taken from this rollout
  mju_copy(warmstart0_.data(), nominal_->warmstart(std::min(1, nominal_->horizon)), m->nv);
  knots_done->store(nominal_->horizon + 1, std::memory_order_release);
  knots_done->notify_all();
}

void IlqgPlanner::WarmStartAndDifferentiate(PlannerTimes* times) {
  const Trajectory& nom = *nominal_;
  const int n = settings_.horizon;
  const int evaluated = static_cast<int>(differentiated_.size());
  // job 0 is the warm-start rollout; job j in 1..evaluated differentiates the running knot
  // differentiated_[j-1] as soon as the rollout has passed it, the last job the final knot. The
  // pool hands out job 0 first, so no worker waits on a rollout not yet begun; on one worker the
  // jobs run in order and never wait. A waiting worker sleeps (a futex, not a spin): on a 2-core
  // robot computer the world's thread needs that core.
  std::atomic<int> knots_done{0};
  Stopwatch watch;
  pool_.ParallelFor(evaluated + 2, [&](int job, int worker) {
    if (job == 0) {
      WarmStart(worker, &knots_done);
      times->rollout = watch.ElapsedMs();
      return;
    }
    const int t = job <= evaluated ? differentiated_[job - 1] : n;
    for (int done = knots_done.load(std::memory_order_acquire); done <= t;
         done = knots_done.load(std::memory_order_acquire)) {
      knots_done.wait(done, std::memory_order_acquire);
    }
    // (a diverged rollout's knots are differentiated too, and discarded below: reading its
    // diverged flag here would race with the rollout, which sets it when it diverges)
    const bool is_final = t == n;
    // MuJoCo resets a data whose state went bad (mocap poses included): set them every job, as
    // they are at the knot's time
    const double time = nom.start_time + t * nom.timestep;
    state_.ApplyMocapAt(data_[worker].get(), time);
    ComputeKnotDerivatives(worker_models_[worker].get(), data_[worker].get(), cost_, time,
                           nom.state(t), is_final ? nullptr : nom.control(t), nom.acceleration(t),
                           nom.residual(t), is_final, settings_.fd_epsilon, settings_.fd_centered,
                           &knot_work_[worker], &knots_[t]);
  });
  if (nom.diverged) return;  // the backward pass is skipped
  // knots in between: linear interpolation of the neighbours' derivatives
  for (int i = 0; i + 1 < evaluated; ++i) {
    const int t0 = differentiated_[i];
    const int t1 = differentiated_[i + 1];
    for (int t = t0 + 1; t < t1; ++t) {
      const double w = static_cast<double>(t - t0) / (t1 - t0);
      const KnotDerivatives& a = knots_[t0];
      const KnotDerivatives& b = knots_[t1];
      KnotDerivatives& k = knots_[t];
      k.A = (1 - w) * a.A + w * b.A;
      k.B = (1 - w) * a.B + w * b.B;
      k.cx = (1 - w) * a.cx + w * b.cx;
      k.cu = (1 - w) * a.cu + w * b.cu;
      k.cxx = (1 - w) * a.cxx + w * b.cxx;
      k.cuu = (1 - w) * a.cuu + w * b.cuu;
      k.cux = (1 - w) * a.cux + w * b.cux;
    }
  }
}

void IlqgPlanner::IncreaseRegularization() {
  mu_factor_ = std::max(mu_factor_ * settings_.regularization_factor, settings_.regularization_factor);
  mu_ = std::max(mu_ * mu_factor_, settings_.regularization_min);
}

void IlqgPlanner::DecreaseRegularization() {
  mu_factor_ = std::min(mu_factor_ / settings_.regularization_factor, 1.0 / settings_.regularization_factor);
  mu_ *= mu_factor_;
  if (mu_ < settings_.regularization_min) mu_ = 0;
}

bool IlqgPlanner::BackwardPassWithRetries() {
  const Trajectory& nom = *nominal_;
  for (int t = 0; t < settings_.horizon; ++t) {
    u_nominal_[t] = Eigen::Map<const Eigen::VectorXd>(nom.control(t), nom.nu);
  }
  while (true) {
    if (backward_.Compute(knots_, u_nominal_, lower_, upper_, mu_)) return true;
    IncreaseRegularization();
    if (mu_ > settings_.regularization_max) {
      mu_ = settings_.regularization_max;
      return false;
    }
  }
}

int IlqgPlanner::LineSearch(double* expected_reduction, int* rollouts) {
  const mjModel* m = model_.get();
  const Trajectory& nom = *nominal_;
  const int nx = TangentDim(m);
  const int nu = m->nu;
  const auto& k = backward_.feedforward();
  const auto& K = backward_.feedback();
  // the candidate of step alpha: u = u_nom + alpha k + K (x - x_nom), warm-started per knot from
  // the nominal's accelerations
  const auto roll_out = [&](int i, int worker) {
    const double alpha = alphas_[i];
    double* dx = policy_work_[worker].data();  // nx values are enough
    Rollout(worker_models_[worker].get(), data_[worker].get(), cost_, state_, nom.start_time, nom.state(0),
            RolloutWarmStart{.per_knot = nom.accelerations.data()},
            [&](int t, const double* x, double* u) {
              StateDifference(m, nom.state(t), x, dx);
              const double* un = nom.control(t);
              for (int r = 0; r < nu; ++r) {
                double v = un[r] + alpha * k[t][r];
                for (int c = 0; c < nx; ++c) v += K[t](r, c) * dx[c];
                u[r] = v;
              }
            },
            candidates_[i].get());
  };
  const int steps = static_cast<int>(alphas_.size());
  const int batch = settings_.line_search_batch > 0 ? std::min(settings_.line_search_batch, steps) : steps;
  int best = -1;
  for (int first = 0; first < steps && best < 0; first += batch) {
    const int count = std::min(batch, steps - first);
    pool_.ParallelFor(count, [&](int job, int worker) { roll_out(first + job, worker); });
    *rollouts += count;
    for (int i = first; i < first + count; ++i) {
      const Trajectory& c = *candidates_[i];
      if (c.diverged) continue;
      const double actual = nom.total_cost - c.total_cost;
      const double expected = backward_.ExpectedReduction(alphas_[i]);
      const bool accepted = expected > 0 ? actual / expected > settings_.accept_ratio : actual > 0;
      if (!accepted) continue;
      if (best < 0 || c.total_cost < candidates_[best]->total_cost) {
        best = i;
        *expected_reduction = expected;
      }
    }
  }
  return best;
}

IterationReport IlqgPlanner::Iterate() {
  IterationReport report;
  if (!has_state_) return report;
  const mjModel* m = model_.get();
  const int nx = TangentDim(m);
  const int nu = m->nu;
  const int n = settings_.horizon;
  Stopwatch total, phase;

  WarmStartAndDifferentiate(&report.times);
  report.warm_start_cost = nominal_->total_cost;
  // the rollout's time is its own; the derivatives' is what remained of the overlapped phase
  report.times.derivatives = phase.ElapsedMs() - report.times.rollout;

  phase.Restart();
  const bool backward_ok = !nominal_->diverged && BackwardPassWithRetries();
  report.times.backward = phase.ElapsedMs();

  phase.Restart();
  int best = -1;
  // at a (local) optimum the pass predicts no improvement: nothing to search, mu stays
  const bool converged =
      backward_ok && backward_.ExpectedReduction(1.0) <= 1e-12 * (1.0 + std::abs(nominal_->total_cost));
  if (backward_ok && !converged) {
    double expected = 0;
    best = LineSearch(&expected, &report.line_search_rollouts);
  }
  report.times.forward = phase.ElapsedMs();

  if (best >= 0) {
    std::swap(nominal_, candidates_[best]);
    report.alpha = alphas_[best];
    report.improved = true;
    DecreaseRegularization();
    // the feedback gains of the accepted step, row-major per knot
    const auto& K = backward_.feedback();
    for (int t = 0; t < n; ++t) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          gains_.data() + t * nu * nx, nu, nx) = K[t] * settings_.feedback_scale;
    }
  } else {
    if (!converged) {
      IncreaseRegularization();
      mu_ = std::min(mu_, settings_.regularization_max);
    }
    if (!has_plan_) {
      std::fill(gains_.begin(), gains_.end(), 0.0);
    } else {
      // the plan in force is the warm start: the last plan shifted to the new start time; its
      // gains shift with it (knot t takes those of the last plan's knot at its time, the last
      // knot's repeating), rather than stay on the knots they were computed for
      const int shift = static_cast<int>(std::lround((nominal_->start_time - last_policy_.start_time()) / nominal_->timestep));
      report.gains_shift = shift;
      ShiftKnotsEarlier(gains_.data(), n, nu * nx, shift);
    }
  }
  // the plan in force: the accepted rollout, or the warm start; never a diverged one
  if (!nominal_->diverged) {
    last_policy_.Set(nominal_->start_time, nominal_->timestep, nominal_->states.data(),
                     nominal_->controls.data(), gains_.data(), nominal_->total_cost, ++updates_);
    last_policy_.SetContactForces(nominal_->contact_forces.data());
    has_plan_ = true;
  }
  report.cost = nominal_->total_cost;
  report.regularization = mu_;
  report.times.total = total.ElapsedMs();
  return report;
}

void IlqgPlanner::AllocatePolicy(Policy* policy) const { policy->Allocate(model_.get(), settings_.horizon); }

void IlqgPlanner::GetPolicy(Policy* policy) const {
  if (!has_plan_) return;
  *policy = last_policy_;  // same sizes: copies without allocating
}

}  // namespace dexmpc
