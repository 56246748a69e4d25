#include "dexmpc/net/peer_map.h"

#include <algorithm>

namespace dexmpc::net {

std::string_view RoleName(Role role) {
  switch (role) {
    case Role::kNone: return "none";
    case Role::kWorld: return "world";
    case Role::kDriver: return "driver";
    case Role::kMocap: return "mocap";
    case Role::kHub: return "hub";
    case Role::kControl: return "control";
  }
  return "?";
}

bool MayReceive(MessageType type, Role from, Role to) {
  // the one table of who sends what to whom (docs/protocol.md)
  struct Edge {
    MessageType type;
    Role from, to;
  };
  static constexpr Edge kEdges[] = {
      {MessageType::kEncoderSamples, Role::kWorld, Role::kDriver},  // the arms' devices
      {MessageType::kEncoderSamples, Role::kDriver, Role::kHub},
      {MessageType::kMotorCommand, Role::kDriver, Role::kWorld},
      {MessageType::kPolicySetpoints, Role::kControl, Role::kDriver},
      {MessageType::kMocapFrame, Role::kWorld, Role::kMocap},  // the cameras
      {MessageType::kMocapFrame, Role::kMocap, Role::kHub},
      {MessageType::kEstimatedState, Role::kHub, Role::kControl},
      {MessageType::kWorldState, Role::kWorld, Role::kControl},
      {MessageType::kWorldCommand, Role::kControl, Role::kWorld},
      {MessageType::kSessionRefused, Role::kDriver, Role::kControl},
  };
  for (const Edge& e : kEdges) {
    if (e.type == type && e.from == from && e.to == to) return true;
  }
  return false;
}

std::vector<std::vector<int>> DefaultDriverArms(int arms) {
  constexpr int kArmsPerDriver = 2;
  std::vector<std::vector<int>> drivers;
  for (int a = 0; a < arms; ++a) {
    if (a % kArmsPerDriver == 0) drivers.emplace_back();
    drivers.back().push_back(a);
  }
  return drivers;
}

PeerMap::PeerMap(std::vector<std::vector<int>> driver_arms) : driver_arms_(std::move(driver_arms)) {}

int PeerMap::DriverOf(int arm) const {
  for (int d = 0; d < num_drivers(); ++d) {
    if (std::find(driver_arms_[d].begin(), driver_arms_[d].end(), arm) != driver_arms_[d].end()) return d;
  }
  return -1;
}

Role PeerMap::RoleOf(int peer) const {
  if (peer == world()) return Role::kWorld;
  if (peer >= driver(0) && peer < driver(num_drivers())) return Role::kDriver;
  if (peer == mocap()) return Role::kMocap;
  if (peer == hub()) return Role::kHub;
  if (peer == control()) return Role::kControl;
  return Role::kNone;
}

bool PeerMap::Drives(int peer, int arm) const {
  if (RoleOf(peer) != Role::kDriver) return false;
  const std::vector<int>& arms = driver_arms_[peer - driver(0)];
  return std::find(arms.begin(), arms.end(), arm) != arms.end();
}

}  // namespace dexmpc::net
