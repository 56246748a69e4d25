/// \file
/// The simulation access (simulation_access.h) of a SimulatedWorld: the plants that run on one
/// (RobotPlant, DistributedPlant) and the world process hand this out.
#pragma once

#include <vector>

#include "dexmpc/experiments/simulation_access.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {

class SimulatedWorldAccess : public SimulationAccess {
 public:
  /// The world must outlive this.
  explicit SimulatedWorldAccess(SimulatedWorld* world);

  void SetTarget(const double pos[3], const double quat[4]) override;
  WorldTruth Truth() const override;
  void MoveBase(int arm, const double pos[3], const double quat[4]) override;
  /// A push lasting until changed: the scripts end it with a zero force.
  void ApplyForce(int body, const double force[3]) override;
  void VaryWorld(const WorldVariation& variation) override { world_->Vary(variation); }
  const mjModel* world_model() const override { return world_->model(); }
  const Platform& world_platform() const override { return world_->platform(); }
  const mjData* world_data() const override { return world_->data(); }
  mjData* mutable_world_data() override { return world_->mutable_data(); }

 private:
  SimulatedWorld* world_;
};

}  // namespace dexmpc
