#include "dexmpc/experiments/world_access.h"

#include "dexmpc/experiments/torque_plant.h"

namespace dexmpc {

SimulatedWorldAccess::SimulatedWorldAccess(SimulatedWorld* world)
    : world_(world),
      object_body_(FindObjectBody(world->model())),
      target_mocap_(FindTargetMocap(world->model())) {
  for (int i = 0; i < world->num_arms(); ++i) tip_sites_.push_back(world->arm(i).tip_site);
}

void SimulatedWorldAccess::SetTarget(const double pos[3]) {
  if (target_mocap_ >= 0) mju_copy3(world_->mutable_data()->mocap_pos + 3 * target_mocap_, pos);
}

WorldTruth SimulatedWorldAccess::Truth() const { return ReadTruth(world_->data(), object_body_, tip_sites_); }

void SimulatedWorldAccess::MoveBase(int arm, const double pos[3], const double quat[4]) {
  world_->MoveBase(arm, Eigen::Vector3d(pos[0], pos[1], pos[2]), Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]));
}

void SimulatedWorldAccess::ApplyForce(int body, const double force[3]) {
  world_->Push(body, Eigen::Vector3d(force[0], force[1], force[2]), Eigen::Vector3d::Zero(), SimulatedWorld::kUntilReplaced);
}

}  // namespace dexmpc
