#include "dexmpc/experiments/world_access.h"

#include "dexmpc/experiments/torque_plant.h"

namespace dexmpc {

SimulatedWorldAccess::SimulatedWorldAccess(SimulatedWorld* world) : world_(world) {}

void SimulatedWorldAccess::SetTarget(const double pos[3], const double quat[4]) {
  const int target = world_->platform().target_mocap();
  if (target < 0) return;
  mju_copy3(world_->mutable_data()->mocap_pos + 3 * target, pos);
  mju_copy4(world_->mutable_data()->mocap_quat + 4 * target, quat);
}

WorldTruth SimulatedWorldAccess::Truth() const { return ReadTruth(world_->model(), world_->data(), world_->platform()); }

void SimulatedWorldAccess::MoveBase(int arm, const double pos[3], const double quat[4]) {
  world_->MoveBase(arm, Eigen::Vector3d(pos[0], pos[1], pos[2]), Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]));
}

void SimulatedWorldAccess::ApplyForce(int body, const double force[3]) {
  world_->Push(body, Eigen::Vector3d(force[0], force[1], force[2]), Eigen::Vector3d::Zero(), SimulatedWorld::kUntilReplaced);
}

}  // namespace dexmpc
