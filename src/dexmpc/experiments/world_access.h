// What scripts, logs and viewers need of a simulated world, and never the controller: the truth
// to log and score, the target shown in it, the scripted base moves and pushes. The plants that
// run on a SimulatedWorld (RobotPlant, DistributedPlant) answer those calls with this.
#pragma once

#include <vector>

#include "dexmpc/experiments/plant.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {

class SimulatedWorldAccess {
 public:
  // The world must outlive this.
  explicit SimulatedWorldAccess(SimulatedWorld* world);

  void SetTarget(const double pos[3]);
  WorldTruth Truth() const;
  void MoveBase(int arm, const double pos[3], const double quat[4]);
  // A push lasting until changed: the scripts end it with a zero force.
  void ApplyForce(int body, const double force[3]);

 private:
  SimulatedWorld* world_;
  int object_body_ = -1, target_mocap_ = -1;
  std::vector<int> tip_sites_;
};

}  // namespace dexmpc
