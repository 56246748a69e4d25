/// \file
/// The simplest plant: the planning model is its own world, the planner sees the true state, and
/// the plan's controls (with its feedback) are applied as they are.
#pragma once

#include <string>
#include <vector>

#include "dexmpc/core/model.h"
#include "dexmpc/experiments/plant.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

class TorquePlant : public Plant, public SimulationAccess {
 public:
  /// Copies the task's model; starts from the task's initial state.
  explicit TorquePlant(const Task& task);

  double time() const override { return d_->time; }
  double control_period() const override { return m_->opt.timestep; }
  void Observe(PlannerState* state) override;
  void Step(const Policy* policy) override;
  const double* applied_controls() const override { return d_->ctrl; }
  SimulationAccess* simulation() override { return this; }

  void SetTarget(const double pos[3], const double quat[4]) override;
  WorldTruth Truth() const override;
  void MoveBase(int arm, const double pos[3], const double quat[4]) override;
  void ApplyForce(int body, const double force[3]) override;
  /// On this plant's copy of the planning model (the planner's own copies keep theirs).
  void VaryWorld(const WorldVariation& variation) override;
  const mjModel* world_model() const override { return m_.get(); }
  const Platform& world_platform() const override { return platform_; }
  const mjData* world_data() const override { return d_.get(); }
  mjData* mutable_world_data() override { return d_.get(); }

  const mjModel* model() const { return m_.get(); }
  mjData* data() { return d_.get(); }

 private:
  ModelPtr m_;
  DataPtr d_;
  std::vector<double> state_, work_;
  Platform platform_;  // the task's
};

/// The object's pose, the fingertips' positions and their contacts with the object in d, a state
/// of m, the platform's model.
WorldTruth ReadTruth(const mjModel* m, const mjData* d, const Platform& platform);

}  // namespace dexmpc
