/// \file
/// iLQG (Tassa, Erez, Todorov 2012) with control limits (Tassa, Mansard, Todorov 2014), run as a
/// receding-horizon planner: each Iterate() warm-starts from the last plan shifted to the newest
/// state, then takes one derivative / backward pass / line-searched forward pass step.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "dexmpc/core/model.h"
#include "dexmpc/core/object_radius.h"
#include "dexmpc/core/thread_pool.h"
#include "dexmpc/planners/ilqg/backward_pass.h"
#include "dexmpc/planners/ilqg/knot_derivatives.h"
#include "dexmpc/planners/ilqg/settings.h"
#include "dexmpc/planners/ilqg/trajectory.h"
#include "dexmpc/planners/planner.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

class IlqgPlanner : public Planner {
 public:
  /// Plans over a copy of the task's model (its timestep and mpr_tolerance set from settings),
  /// on `threads` workers (including the calling thread). All memory is taken here. The task's
  /// cost is borrowed, not copied: the task must outlive the planner.
  /// Its copies collide spheres with cylinders as the task's model does, or in closed form with
  /// settings.analytic_sphere_cylinder (core/sphere_cylinder_collision.h).
  IlqgPlanner(const Task& task, const IlqgSettings& settings, int threads);
  ~IlqgPlanner() override;
  IlqgPlanner(const IlqgPlanner&) = delete;
  IlqgPlanner& operator=(const IlqgPlanner&) = delete;

  void SetState(const PlannerState& state) override;
  /// Sets the mass of the platform's object (core/platform.h; and scales its inertia) and its
  /// radius (core/object_radius.h: the round geoms of the body, from the task model's radii; a
  /// change that would leave a geom under 1 mm is not applied) in every model copy. A NaN keeps
  /// the value in force.
  void SetObjectParameters(const ObjectParameters& object) override;
  IterationReport Iterate() override;
  void GetPolicy(Policy* policy) const override;
  void AllocatePolicy(Policy* policy) const override;
  void Reset() override;
  int iterations_per_update() const override { return settings_.iterations; }

  const mjModel* model() const { return model_.get(); }
  /// The mass the planner gives the object (the model's until SetObjectParameters sets another).
  double object_mass() const { return object_body_ >= 0 ? model_->body_mass[object_body_] : NAN; }
  /// The change of the object's radius from the task model's the planner plans with (m; 0 until
  /// SetObjectParameters sets one, NaN for a model without the object's cylinder).
  double object_radius_change() const { return object_radius_ ? object_radius_change_ : NAN; }
  const IlqgSettings& settings() const { return settings_; }
  const Trajectory& nominal() const { return *nominal_; }
  const BackwardPass& backward_pass() const { return backward_; }
  double regularization() const { return mu_; }
  /// The derivatives of the last iteration, knots 0..horizon.
  const std::vector<KnotDerivatives>& derivatives() const { return knots_; }

 private:
  // Rolls the last plan out from the new state into nominal_ on `worker`, storing in knots_done
  // how many knots are complete as it goes (horizon + 1 at the end).
  void WarmStart(int worker, std::atomic<int>* knots_done);
  // The warm start and the knots' derivatives, overlapped on the pool; fills times->rollout.
  void WarmStartAndDifferentiate(PlannerTimes* times);
  bool BackwardPassWithRetries();
  // Rolls out the step sizes in batches of settings_.line_search_batch, largest first, each batch
  // in parallel, up to the first batch with an accepted step; returns the index of that batch's
  // lowest-cost accepted step, or -1.
  // Adds the number of candidates rolled out to *rollouts.
  int LineSearch(double* expected_reduction, int* rollouts);
  void IncreaseRegularization();
  void DecreaseRegularization();

  ModelPtr model_;
  const Cost& cost_;  // the task's (borrowed: see the constructor)
  IlqgSettings settings_;
  ThreadPool pool_;
  // one model copy and one mjData per worker: mjd_transitionFD in MuJoCo 2.2.2 may write to the
  // model it is given (its const is cast away), so workers must not share one
  std::vector<ModelPtr> worker_models_;
  std::vector<DataPtr> data_;              // one per worker
  std::vector<KnotWorkspace> knot_work_;   // one per worker
  std::vector<std::vector<double>> policy_work_;  // one per worker: Policy::Action scratch

  PlannerState state_;
  bool has_state_ = false;
  // the object's body (or -1) and its mass and inertia in the task's model
  int object_body_ = -1;
  double object_mass0_ = 0;
  double object_inertia0_[3] = {0, 0, 0};
  // the object's round geoms as the task's model has them, and the change applied to them
  std::optional<ObjectRadius> object_radius_;
  double object_radius_change_ = 0;
  std::vector<double> warmstart0_;  // solver warm start for the first knot

  // the plan of the last iteration (the warm start of the next)
  Policy last_policy_;
  bool has_plan_ = false;
  uint64_t updates_ = 0;

  std::unique_ptr<Trajectory> nominal_;
  std::vector<std::unique_ptr<Trajectory>> candidates_;  // one per step size
  std::vector<double> alphas_;
  std::vector<KnotDerivatives> knots_;
  std::vector<int> differentiated_;  // the running knots differentiated (DifferentiatedKnots)
  std::vector<Eigen::VectorXd> u_nominal_;
  Eigen::VectorXd lower_, upper_;
  BackwardPass backward_;
  std::vector<double> gains_;  // horizon x nu x nx, row-major K of the accepted plan
  double mu_ = 0;
  double mu_factor_ = 1;
};

}  // namespace dexmpc
