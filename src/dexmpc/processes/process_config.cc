#include "dexmpc/processes/process_config.h"

#include <algorithm>
#include <optional>
#include <set>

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

}  // namespace

std::vector<net::Address> ProcessConfig::peers() const {
  const PeerMap map = peer_map();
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
  {
    TomlTable s = file.Table("network");
    std::string host;
    if (s.ReadString("host", &host)) {
      if (host.empty()) throw InputError(path, s.Key("host"), "must be a numeric IP address");
      for (net::Address* a : {&c.world, &c.mocapd, &c.hub, &c.control}) a->host = host;
      for (net::Address& a : c.robotd) a.host = host;
    }
    ReadScaled(s, "max_age_ms", 1e-3, 1, 10000, &c.max_age);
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
  if (c.robotd.size() != c.robotd_arms.size()) {
    throw InputError(path, "ports.robotd", "needs one port per driver of robotd.arms (" +
                                              std::to_string(c.robotd_arms.size()) + ")");
  }
  std::set<uint16_t> ports;
  for (const net::Address& a : c.peers()) {
    if (!ports.insert(a.port).second) throw InputError(path, "ports", "port " + std::to_string(a.port) + " is given twice");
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
