/// \file
/// The distributed system's peers and what each may send to whom.
///
/// Peers are numbered as the nodes' datagrams are addressed, and each one's sender id is its
/// number: the world 0, the drivers 1 .. D, the mocap D + 1, the hub D + 2, the control D + 3.
/// Built from the drivers' arms: the processes' config (processes/process_config.h) and the
/// in-process distributed plant (experiments/distributed_plant.h) both number their nodes by it.
/// A value; built at start-up.
///
/// Who may send what to whom is the one table of MayReceive (docs/protocol.md, "Who sends what"):
/// every receiver's filter (net/receive_filter.h) refuses a datagram of a type its sender's role
/// may not send to the receiver's role, and one naming an arm its driver does not drive.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "dexmpc/net/messages.h"

namespace dexmpc::net {

enum class Role : uint8_t { kNone = 0, kWorld, kDriver, kMocap, kHub, kControl };
std::string_view RoleName(Role role);

/// Whether a peer of role `from` may send a message of `type` to a peer of role `to`.
bool MayReceive(MessageType type, Role from, Role to);

/// The platform's arms, two per driver in order ({{0, 1}, {2, 3}} for four): the default drivers.
std::vector<std::vector<int>> DefaultDriverArms(int arms);

class PeerMap {
 public:
  static constexpr int kMaxPeers = 64;  ///< sender ids 0 .. 63

  /// driver_arms[d]: the platform arms driver d drives.
  explicit PeerMap(std::vector<std::vector<int>> driver_arms);

  int num_drivers() const { return static_cast<int>(driver_arms_.size()); }
  int world() const { return 0; }
  int driver(int d) const { return 1 + d; }
  int mocap() const { return 1 + num_drivers(); }
  int hub() const { return 2 + num_drivers(); }
  int control() const { return 3 + num_drivers(); }
  int size() const { return 4 + num_drivers(); }  ///< peers 0 .. size() - 1

  const std::vector<int>& arms_of(int d) const { return driver_arms_.at(d); }
  /// The driver of platform arm `arm` (-1: none).
  int DriverOf(int arm) const;

  /// The role of peer `peer` (kNone for a number that is no peer).
  Role RoleOf(int peer) const;
  /// Whether peer `peer` is a driver that drives platform arm `arm`.
  bool Drives(int peer, int arm) const;

 private:
  std::vector<std::vector<int>> driver_arms_;
};

}  // namespace dexmpc::net
