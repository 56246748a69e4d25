#include "dexmpc/distributed/peer_map.h"

#include <algorithm>

namespace dexmpc {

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

}  // namespace dexmpc
