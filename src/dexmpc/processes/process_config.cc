#include "dexmpc/processes/process_config.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include <toml++/toml.h>

#include "dexmpc/core/error.h"

namespace dexmpc {
namespace {

std::string Line(const toml::node& node) { return " (line " + std::to_string(node.source().begin.line) + ")"; }

// One table of the file: typed reads of its keys, and every key it has that nobody read is an
// error (a misspelt key would otherwise be ignored silently).
class Section {
 public:
  Section(const std::string& path, const toml::table& root, const std::string& name) : path_(path), name_(name) {
    if (const toml::node* node = root.get(name)) {
      table_ = node->as_table();
      if (!table_) throw InputError(path_, name, "must be a table [" + name + "]" + Line(*node));
    }
  }
  ~Section() noexcept(false) {
    if (!table_ || std::uncaught_exceptions() > 0) return;
    for (const auto& [key, node] : *table_) {
      if (!read_.count(std::string(key.str()))) {
        throw InputError(path_, name_ + "." + std::string(key.str()), "unknown key" + Line(node));
      }
    }
  }
  const toml::node* Get(const char* key) {
    read_.insert(key);
    return table_ ? table_->get(key) : nullptr;
  }
  void Number(const char* key, double unit, double lo, double hi, double* out) {
    const toml::node* node = Get(key);
    if (!node) return;
    const std::optional<double> v = node->value<double>();
    if (!v || !std::isfinite(*v) || *v < lo || *v > hi) {
      throw InputError(path_, Where(key), "must be a number in [" + Format(lo) + ", " + Format(hi) + "]" + Line(*node));
    }
    *out = *v * unit;
  }
  void Port(const char* key, net::Address* out) {
    const toml::node* node = Get(key);
    if (node) out->port = PortOf(*node, key);
  }
  void Ports(const char* key, std::vector<net::Address>* out) {
    const toml::node* node = Get(key);
    if (!node) return;
    const toml::array* array = node->as_array();
    if (!array || array->empty()) throw InputError(path_, Where(key), "must be a list of ports" + Line(*node));
    out->assign(array->size(), out->empty() ? net::Address{} : out->front());
    for (size_t i = 0; i < array->size(); ++i) (*out)[i].port = PortOf((*array)[i], key);
  }
  std::string Where(const char* key) const { return name_ + "." + key; }
  const std::string& path() const { return path_; }

 private:
  static std::string Format(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return b;
  }
  uint16_t PortOf(const toml::node& node, const char* key) const {
    const std::optional<int64_t> v = node.value<int64_t>();
    if (!v || *v < 1 || *v > 65535) throw InputError(path_, Where(key), "must be a port in [1, 65535]" + Line(node));
    return static_cast<uint16_t>(*v);
  }
  const std::string& path_;
  std::string name_;
  const toml::table* table_ = nullptr;
  std::set<std::string> read_;
};

}  // namespace

std::vector<net::Address> ProcessConfig::peers() const {
  std::vector<net::Address> out = {world};
  out.insert(out.end(), robotd.begin(), robotd.end());
  out.push_back(mocapd);
  out.push_back(hub);
  out.push_back(control);
  return out;
}

int ProcessConfig::DriverOf(int arm) const {
  for (size_t d = 0; d < robotd_arms.size(); ++d) {
    if (std::count(robotd_arms[d].begin(), robotd_arms[d].end(), arm)) return static_cast<int>(d);
  }
  return -1;
}

ProcessConfig ReadProcessConfig(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, "", std::string(e.description()) + " (line " + std::to_string(e.source().begin.line) + ")");
  }
  for (const auto& [key, node] : root) {
    static const std::set<std::string> kSections = {"network", "ports", "robotd", "hub", "control", "faults", "launch"};
    if (!kSections.count(std::string(key.str()))) throw InputError(path, std::string(key.str()), "unknown section" + Line(node));
  }
  ProcessConfig c;
  c.path = path;
  {
    Section s(path, root, "network");
    if (const toml::node* node = s.Get("host")) {
      const std::optional<std::string> host = node->value<std::string>();
      if (!host || host->empty()) throw InputError(path, s.Where("host"), "must be a numeric IP address" + Line(*node));
      for (net::Address* a : {&c.world, &c.mocapd, &c.hub, &c.control}) a->host = *host;
      for (net::Address& a : c.robotd) a.host = *host;
    }
    s.Number("max_age_ms", 1e-3, 1, 10000, &c.max_age);
  }
  {
    Section s(path, root, "ports");
    s.Port("world", &c.world);
    s.Ports("robotd", &c.robotd);
    s.Port("mocapd", &c.mocapd);
    s.Port("hub", &c.hub);
    s.Port("control", &c.control);
  }
  {
    Section s(path, root, "robotd");
    if (const toml::node* node = s.Get("arms")) {
      const toml::array* drivers = node->as_array();
      auto bad = [&] { return InputError(path, s.Where("arms"), "must be a list of lists of one or two arms, e.g. [[0, 1], [2, 3]]" + Line(*node)); };
      if (!drivers || drivers->empty()) throw bad();
      c.robotd_arms.clear();
      for (const toml::node& d : *drivers) {
        const toml::array* arms = d.as_array();
        if (!arms || arms->empty() || arms->size() > 2) throw bad();
        std::vector<int> list;
        for (const toml::node& a : *arms) {
          const std::optional<int64_t> v = a.value<int64_t>();
          if (!v || *v < 0 || *v > 63) throw bad();
          list.push_back(static_cast<int>(*v));
        }
        c.robotd_arms.push_back(list);
      }
    }
    s.Number("setpoint_timeout_ms", 1e-3, 1, 1000, &c.setpoint_timeout);
  }
  {
    Section s(path, root, "hub");
    s.Number("rate_hz", 1, 10, 5000, &c.hub_rate);
  }
  {
    Section s(path, root, "control");
    s.Number("state_timeout_ms", 1e-3, 1, 1000, &c.state_timeout);
  }
  {
    Section s(path, root, "faults");
    s.Number("loss", 1, 0, 1, &c.faults.loss);
    s.Number("jitter_ms", 1e-3, 0, 100, &c.faults.jitter);
    s.Number("duplication", 1, 0, 1, &c.faults.duplication);
    s.Number("reordering", 1, 0, 1, &c.faults.reordering);
    double seed = c.faults.seed;
    s.Number("seed", 1, 0, 4294967295.0, &seed);
    c.faults.seed = static_cast<uint32_t>(seed);
  }
  {
    Section s(path, root, "launch");
    s.Number("startup_timeout_s", 1, 1, 600, &c.startup_timeout);
  }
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
