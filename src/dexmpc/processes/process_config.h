// The distributed system's configuration (one TOML file, docs/distributed.md): where each
// process listens, which arms each driver drives, the loops' rates and timeouts, and the faults
// injected at the network's receivers. Every process and `launch` read the same file; the
// defaults are the paper's set on loopback.
//
// Peers are numbered by the one PeerMap (distributed/peer_map.h) built from robotd_arms.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dexmpc/distributed/peer_map.h"
#include "dexmpc/net/fault_injector.h"
#include "dexmpc/net/udp_socket.h"
#include "dexmpc/robot/command_limits.h"

namespace dexmpc {

struct ProcessConfig {
  std::string path;  // the file read ("" for the defaults)

  net::Address world{"127.0.0.1", 47200};
  std::vector<net::Address> robotd = {{"127.0.0.1", 47201}, {"127.0.0.1", 47202}};
  net::Address mocapd{"127.0.0.1", 47203};
  net::Address hub{"127.0.0.1", 47204};
  net::Address control{"127.0.0.1", 47205};

  std::vector<std::vector<int>> robotd_arms = DefaultDriverArms(4);  // per driver, at most two
  double setpoint_timeout = 0.05;  // s: a driver then damps its arms
  CommandLimitSettings limits;     // the drivers' limits on every arm (robot/command_limits.h)
  double state_timeout = 0.02;     // s: the controller then stops planning from its state
  double hub_rate = 1000;          // Hz: states sent to the controller
  double max_age = 0.1;            // s: receivers drop datagrams older than this
  net::FaultSettings faults;       // at the drivers', hub's and controller's receivers
  double startup_timeout = 30;     // s: launch waits this long for the first state

  int num_drivers() const { return static_cast<int>(robotd.size()); }
  // the peers' numbers, from robotd_arms
  PeerMap peer_map() const { return PeerMap(robotd_arms); }
  // every peer's address, indexed by peer number
  std::vector<net::Address> peers() const;
};

// Reads a config file: every key is optional (the defaults above); an unknown key, a value of the
// wrong type or out of range, or drivers that do not cover arms 0 .. n-1 once each throws
// InputError naming the file, the key and the problem.
ProcessConfig ReadProcessConfig(const std::string& path);

// Checks the config against a platform of `arms` arms (every arm driven once); throws InputError.
void CheckArms(const ProcessConfig& config, int arms);

}  // namespace dexmpc
