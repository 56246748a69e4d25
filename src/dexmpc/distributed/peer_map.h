// The distributed system's peers, numbered as the nodes' datagrams are addressed (and each
// process's sender id is its number): the world 0, the drivers 1 .. D, the mocap D + 1, the hub
// D + 2, the control D + 3. Built from the drivers' arms: the processes' config
// (processes/process_config.h) and the in-process distributed plant (experiments/
// distributed_plant.h) both number their nodes by it. A value; built at start-up.
#pragma once

#include <vector>

namespace dexmpc {

// The platform's arms, two per driver in order ({{0, 1}, {2, 3}} for four): the default drivers.
std::vector<std::vector<int>> DefaultDriverArms(int arms);

class PeerMap {
 public:
  // driver_arms[d]: the platform arms driver d drives.
  explicit PeerMap(std::vector<std::vector<int>> driver_arms);

  int num_drivers() const { return static_cast<int>(driver_arms_.size()); }
  int world() const { return 0; }
  int driver(int d) const { return 1 + d; }
  int mocap() const { return 1 + num_drivers(); }
  int hub() const { return 2 + num_drivers(); }
  int control() const { return 3 + num_drivers(); }
  int size() const { return 4 + num_drivers(); }  // peers 0 .. size() - 1

  const std::vector<int>& arms_of(int d) const { return driver_arms_.at(d); }
  // The driver of platform arm `arm` (-1: none).
  int DriverOf(int arm) const;

 private:
  std::vector<std::vector<int>> driver_arms_;
};

}  // namespace dexmpc
