#include "dexmpc/processes/process_config.h"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <set>

#include <asio/ip/address.hpp>

#include "dexmpc/config/toml_reader.h"
#include "dexmpc/core/error.h"

namespace dexmpc {
namespace {

// The value of an optional key in [lo, hi] (in the file's unit), times unit, into *out.
void ReadScaled(TomlTable& t, const char* key, double unit, double lo, double hi, double* out) {
  double v = 0;
  if (t.ReadNumber(key, &v, lo, hi)) *out = v * unit;
}

void ReadPort(TomlTable& t, const char* key, net::Address* out) {
  int64_t port = 0;
  if (t.ReadInteger(key, &port, 1, 65535)) out->port = static_cast<uint16_t>(port);
}

enum class HostKind { kLoopback, kName, kNetwork, kWildcard };

HostKind KindOf(const std::string& host) {
  if (host == "localhost") return HostKind::kLoopback;
  asio::error_code error;
  const asio::ip::address a = asio::ip::make_address(host, error);
  if (error) return HostKind::kName;
  if (a.is_unspecified()) return HostKind::kWildcard;
  return a.is_loopback() ? HostKind::kLoopback : HostKind::kNetwork;
}

void ReadHost(TomlTable& t, const char* key, net::Address* out) {
  std::string host;
  if (!t.ReadString(key, &host)) return;
  if (host.empty()) throw InputError(t.path(), t.Key(key), "must be a host name or an IP address");
  out->host = host;
}

}  // namespace

net::ReceiveRules ProcessConfig::receive_rules() const {
  net::ReceiveRules r;
  r.peers = peer_map();
  r.max_age = max_age;
  r.max_future = max_future;
  r.session_timeout = max_age;
  r.key = key;
  return r;
}

std::vector<net::Address> ProcessConfig::peers() const {
  const net::PeerMap map = peer_map();
  std::vector<net::Address> out(map.size());
  out[map.world()] = world;
  for (int d = 0; d < num_drivers(); ++d) out[map.driver(d)] = robotd[d];
  out[map.mocap()] = mocapd;
  out[map.hub()] = hub;
  out[map.control()] = control;
  return out;
}

ProcessConfig ReadProcessConfig(const std::string& path) {
  const toml::table root = ParseTomlFile(path);
  TomlTable file(path, &root);
  ProcessConfig c;
  c.path = path;
  std::optional<bool> authenticate;  // network.authenticate, when given
  {
    TomlTable s = file.Table("network");
    net::Address every;
    if (s.Find("host")) {
      ReadHost(s, "host", &every);
      for (net::Address* a : {&c.world, &c.mocapd, &c.hub, &c.control}) a->host = every.host;
      for (net::Address& a : c.robotd) a.host = every.host;
    }
    ReadScaled(s, "max_age_ms", 1e-3, 1, 10000, &c.max_age);
    ReadScaled(s, "max_future_ms", 1e-3, 0, 1000, &c.max_future);
    if (s.Find("allow_any_address")) c.allow_any_address = s.RequireBoolean("allow_any_address");
    if (s.Find("authenticate")) authenticate = s.RequireBoolean("authenticate");
    s.ReadString("key_file", &c.key_file);
    s.RejectUnreadKeys();
  }
  {
    TomlTable s = file.Table("ports");
    ReadPort(s, "world", &c.world);
    if (const toml::node* node = s.Find("robotd")) {
      const toml::array* array = node->as_array();
      if (!array || array->empty()) throw InputError(path, s.Key("robotd"), "must be a list of ports (" + TomlLine(*node) + ")");
      c.robotd.assign(array->size(), c.robotd.empty() ? net::Address{} : c.robotd.front());
      for (size_t i = 0; i < array->size(); ++i) c.robotd[i].port = static_cast<uint16_t>(s.IntegerOf((*array)[i], "robotd", 1, 65535));
    }
    ReadPort(s, "mocapd", &c.mocapd);
    ReadPort(s, "hub", &c.hub);
    ReadPort(s, "control", &c.control);
    s.RejectUnreadKeys();
  }
  {
    // each process's own host, over network.host
    TomlTable s = file.Table("hosts");
    ReadHost(s, "world", &c.world);
    if (const toml::node* node = s.Find("robotd")) {
      const toml::array* array = node->as_array();
      if (!array || array->size() != c.robotd.size() || !array->is_homogeneous(toml::node_type::string)) {
        throw InputError(path, s.Key("robotd"), "must be a list of one host per driver (" + std::to_string(c.robotd.size()) +
                                                   ", as ports.robotd) (" + TomlLine(*node) + ")");
      }
      for (size_t i = 0; i < array->size(); ++i) {
        c.robotd[i].host = *(*array)[i].value<std::string>();
        if (c.robotd[i].host.empty()) throw InputError(path, s.Key("robotd"), "a host is empty");
      }
    }
    ReadHost(s, "mocapd", &c.mocapd);
    ReadHost(s, "hub", &c.hub);
    ReadHost(s, "control", &c.control);
    s.RejectUnreadKeys();
  }
  {
    TomlTable s = file.Table("robotd");
    if (const toml::node* node = s.Find("arms")) {
      const toml::array* drivers = node->as_array();
      auto bad = [&] {
        return InputError(path, s.Key("arms"), "must be a list of lists of one or two arms, e.g. [[0, 1], [2, 3]] (" + TomlLine(*node) + ")");
      };
      if (!drivers || drivers->empty()) throw bad();
      c.robotd_arms.clear();
      for (const toml::node& d : *drivers) {
        const toml::array* arms = d.as_array();
        if (!arms || arms->empty() || arms->size() > 2) throw bad();
        std::vector<int> list;
        for (const toml::node& a : *arms) {
          const std::optional<int64_t> v = a.is_integer() ? a.value<int64_t>() : std::nullopt;
          if (!v || *v < 0 || *v > 63) throw bad();
          list.push_back(static_cast<int>(*v));
        }
        c.robotd_arms.push_back(list);
      }
    }
    ReadScaled(s, "setpoint_timeout_ms", 1e-3, 1, 1000, &c.setpoint_timeout);
    s.RejectUnreadKeys();
  }
  {
    TomlTable s = file.Table("limits");
    CommandLimitSettings& l = c.limits;
    for (const char* joint : {"yaw", "thigh", "shin"}) {
      const int j = joint[0] == 'y' ? 0 : joint[0] == 't' ? 1 : 2;
      const std::string key = std::string(joint) + "_range_deg";
      if (const toml::node* node = s.Find(key.c_str())) {
        const toml::array* range = node->as_array();
        if (!range || range->size() != 2) throw InputError(path, s.Key(key), "must be [low, high] in degrees (" + TomlLine(*node) + ")");
        l.position_low[j] = s.NumberOf((*range)[0], key, -360, 360) * kDegree;
        l.position_high[j] = s.NumberOf((*range)[1], key, -360, 360) * kDegree;
      }
    }
    ReadScaled(s, "range_margin_rad", 1, 0, 0.5, &l.range_margin);
    ReadScaled(s, "slew_rate_rad_s", 1, 0.01, 1000, &l.slew_rate);
    ReadScaled(s, "torque_limit_nm", 1, 0.001, 10, &l.torque_limit);
    ReadScaled(s, "velocity_limit_rad_s", 1, 0.01, 100, &l.velocity_limit);
    s.RejectUnreadKeys();
    try {
      CheckCommandLimitSettings(l);
    } catch (const std::invalid_argument& e) {
      throw InputError(path, "limits", e.what());
    }
  }
  {
    TomlTable s = file.Table("hub");
    ReadScaled(s, "rate_hz", 1, 10, 5000, &c.hub_rate);
    s.RejectUnreadKeys();
  }
  {
    TomlTable s = file.Table("control");
    ReadScaled(s, "state_timeout_ms", 1e-3, 1, 1000, &c.state_timeout);
    s.RejectUnreadKeys();
  }
  {
    TomlTable s = file.Table("faults");
    ReadScaled(s, "loss", 1, 0, 1, &c.faults.loss);
    ReadScaled(s, "jitter_ms", 1e-3, 0, 100, &c.faults.jitter);
    ReadScaled(s, "duplication", 1, 0, 1, &c.faults.duplication);
    ReadScaled(s, "reordering", 1, 0, 1, &c.faults.reordering);
    int64_t seed = 0;
    if (s.ReadInteger("seed", &seed, 0, 4294967295)) c.faults.seed = static_cast<uint32_t>(seed);
    s.RejectUnreadKeys();
  }
  {
    TomlTable s = file.Table("launch");
    ReadScaled(s, "startup_timeout_s", 1, 1, 600, &c.startup_timeout);
    s.RejectUnreadKeys();
  }
  file.RejectUnreadKeys("unknown section");
  if (c.peer_map().size() > net::PeerMap::kMaxPeers) {
    throw InputError(path, "robotd.arms", "at most " + std::to_string(net::PeerMap::kMaxPeers - 4) +
                                              " drivers: every peer's number is a sender id below " +
                                              std::to_string(net::PeerMap::kMaxPeers));
  }
  if (c.robotd.size() != c.robotd_arms.size()) {
    throw InputError(path, "ports.robotd", "needs one port per driver of robotd.arms (" +
                                              std::to_string(c.robotd_arms.size()) + ")");
  }
  std::set<std::pair<std::string, uint16_t>> ports;
  bool networked = false;  // an address that is not loopback
  for (const net::Address& a : c.peers()) {
    if (!ports.insert({a.host, a.port}).second) {
      throw InputError(path, "ports", a.ToString() + " is given twice");
    }
    const HostKind kind = KindOf(a.host);
    networked |= kind != HostKind::kLoopback;
    if (kind == HostKind::kWildcard) {
      throw InputError(path, "hosts", a.host + ": the wildcard address is no peer's: name each process's own host");
    }
    if (kind == HostKind::kNetwork && !c.allow_any_address) {
      throw InputError(path, "hosts", a.host + ": only loopback addresses and host names are taken (a host name says "
                                          "which machine is meant); set network.allow_any_address = true for a numeric one");
    }
  }
  if (authenticate.value_or(networked || !c.key_file.empty())) {
    if (c.key_file.empty()) {
      throw InputError(path, "network.key_file",
                       networked ? "the set names a non-loopback address, so its datagrams are authenticated: give the "
                                   "shared key's file (or network.authenticate = false on a network of your own)"
                                 : "network.authenticate needs the shared key's file");
    }
    std::filesystem::path key = c.key_file;
    if (key.is_relative()) key = std::filesystem::path(path).parent_path() / key;
    try {
      c.key = net::ReadMacKey(key.string());
    } catch (const net::NetError& e) {
      throw InputError(path, "network.key_file", e.what());
    }
  }
  return c;
}

void CheckArms(const ProcessConfig& c, int arms) {
  const std::string file = c.path.empty() ? "(default config)" : c.path;
  std::vector<int> seen(arms, 0);
  for (const std::vector<int>& list : c.robotd_arms) {
    for (int a : list) {
      if (a >= arms) throw InputError(file, "robotd.arms", "arm " + std::to_string(a) + ": the platform has " + std::to_string(arms));
      ++seen[a];
    }
  }
  for (int a = 0; a < arms; ++a) {
    if (seen[a] != 1) throw InputError(file, "robotd.arms", "arm " + std::to_string(a) + " must be driven by exactly one driver");
  }
}

}  // namespace dexmpc
