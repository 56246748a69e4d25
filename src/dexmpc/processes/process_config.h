/// \file
/// The distributed system's configuration (one TOML file, docs/distributed.md): where each
/// process listens (its host and port; a process's datagrams must come from there), which arms
/// each driver drives, the loops' rates and timeouts, the datagrams' authentication and the faults
/// injected at the network's receivers. Every process and `launch` read the same file; the
/// defaults are the paper's set on loopback, unauthenticated.
///
/// Addresses are loopback (127.x.y.z, ::1, localhost) or host names, resolved when a process
/// starts; any other (a numeric address on a network, the wildcard) is refused unless
/// network.allow_any_address is set. A set that names a non-loopback address authenticates its
/// datagrams (network.authenticate, default: whether it names one) with the key of
/// network.key_file (net/mac_key.h).
///
/// Peers are numbered by the one PeerMap (net/peer_map.h) built from robotd_arms.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dexmpc/net/peer_map.h"
#include "dexmpc/net/fault_injector.h"
#include "dexmpc/net/receive_filter.h"
#include "dexmpc/net/udp_socket.h"
#include "dexmpc/robot/command_limits.h"

namespace dexmpc {

struct ProcessConfig {
  std::string path;  ///< the file read ("" for the defaults)

  net::Address world{"127.0.0.1", 47200};
  std::vector<net::Address> robotd = {{"127.0.0.1", 47201}, {"127.0.0.1", 47202}};
  net::Address mocapd{"127.0.0.1", 47203};
  net::Address hub{"127.0.0.1", 47204};
  net::Address control{"127.0.0.1", 47205};

  std::vector<std::vector<int>> robotd_arms = net::DefaultDriverArms(4);  ///< per driver, at most two
  double setpoint_timeout = 0.05;  ///< s: a driver then damps its arms
  CommandLimitSettings limits;     ///< the drivers' limits on every arm (robot/command_limits.h)
  double state_timeout = 0.02;     ///< s: the controller then stops planning from its state
  double hub_rate = 1000;          ///< Hz: states sent to the controller
  double max_age = 0.1;            ///< s: receivers drop datagrams older than this
  double max_future = 0.02;        ///< s: and those dated further ahead of their clock
  bool allow_any_address = false;  ///< addresses other than loopback and host names
  std::string key_file;            ///< the key's file ("": none), as given
  std::optional<net::MacKey> key;  ///< read from key_file when the set authenticates
  net::FaultSettings faults;       ///< at the drivers', hub's and controller's receivers
  double startup_timeout = 30;     ///< s: launch waits this long for the first state

  int num_drivers() const { return static_cast<int>(robotd.size()); }
  /// the peers' numbers, from robotd_arms
  net::PeerMap peer_map() const { return net::PeerMap(robotd_arms); }
  /// every peer's address, indexed by peer number
  std::vector<net::Address> peers() const;
  /// what every receiver of the set checks (a driver's session timeout is its setpoint_timeout)
  net::ReceiveRules receive_rules() const;
};

/// Reads a config file (and its key file, a path relative to the config's folder): every key is
/// optional (the defaults above); an unknown key, a value of the wrong type or out of range, an
/// address that is neither loopback nor a host name (without allow_any_address), an
/// authenticated set without a key file, a key file readable by others, or drivers that do not
/// cover arms 0 .. n-1 once each throws InputError naming the file, the key and the problem.
ProcessConfig ReadProcessConfig(const std::string& path);

/// Checks the config against a platform of `arms` arms (every arm driven once); throws InputError.
void CheckArms(const ProcessConfig& config, int arms);

}  // namespace dexmpc
