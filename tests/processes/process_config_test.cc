// The processes' config file: the defaults are the paper's set on loopback; every key is read;
// a misspelt key, a wrong value and an inconsistent set are errors naming the file and the key.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/processes/process_config.h"

namespace dexmpc {
namespace {

std::string Write(const std::string& text) {
  static int n = 0;
  const std::string path =
      (std::filesystem::temp_directory_path() / ("dexmpc_config_" + std::to_string(getpid()) + "_" + std::to_string(n++) + ".toml")).string();
  std::ofstream(path) << text;
  return path;
}

// The message of the InputError reading `text` throws ("" when none).
std::string ErrorOf(const std::string& text) {
  const std::string path = Write(text);
  try {
    ReadProcessConfig(path);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return e.what();
  }
  return "";
}

TEST(ProcessConfig, TheDefaultsAreThePapersSetOnLoopback) {
  const ProcessConfig c;
  EXPECT_EQ(c.num_drivers(), 2);
  EXPECT_EQ(c.robotd_arms, (std::vector<std::vector<int>>{{0, 1}, {2, 3}}));
  EXPECT_EQ(c.world.host, "127.0.0.1");
  EXPECT_EQ(c.peers().size(), 6u);
  EXPECT_EQ(c.peers()[c.peer_map().hub()].port, c.hub.port);
  EXPECT_EQ(c.peers()[c.peer_map().control()].port, c.control.port);
  EXPECT_EQ(c.peer_map().DriverOf(3), 1);
  EXPECT_EQ(c.peer_map().DriverOf(4), -1);
  EXPECT_NO_THROW(CheckArms(c, 4));
  EXPECT_THROW(CheckArms(c, 5), InputError);  // arm 4 has no driver
  EXPECT_THROW(CheckArms(c, 3), InputError);  // arm 3 is not the platform's
}

// The committed configs read, each for its own platform: the four-arm sets and the three-arm one.
TEST(ProcessConfig, TheCommittedConfigsFitTheirPlatforms) {
  const std::string configs = std::string(DEXMPC_SOURCE_DIR) + "/configs/";
  for (const char* four : {"loopback.toml", "faulty_network.toml"}) {
    EXPECT_NO_THROW(CheckArms(ReadProcessConfig(configs + four), 4)) << four;
  }
  const ProcessConfig three = ReadProcessConfig(configs + "three_arms.toml");
  EXPECT_NO_THROW(CheckArms(three, 3));
  EXPECT_THROW(CheckArms(three, 4), InputError);
  EXPECT_EQ(three.peer_map().DriverOf(2), 1);
  EXPECT_NE(three.hub.port, ProcessConfig{}.hub.port);  // runs beside the default set
}

TEST(ProcessConfig, EveryKeyIsRead) {
  const ProcessConfig c = ReadProcessConfig(Write(R"(
[network]
host = "127.0.0.2"
max_age_ms = 50
[ports]
world = 41000
robotd = [41001, 41002, 41003]
mocapd = 41004
hub = 41005
control = 41006
[robotd]
arms = [[0], [1, 2], [3]]
setpoint_timeout_ms = 40
[hub]
rate_hz = 500
[control]
state_timeout_ms = 25
[faults]
loss = 0.1
jitter_ms = 5
duplication = 0.01
reordering = 0.02
seed = 7
[launch]
startup_timeout_s = 12
)"));
  EXPECT_EQ(c.num_drivers(), 3);
  EXPECT_EQ(c.robotd[2].port, 41003);
  EXPECT_EQ(c.robotd[2].host, "127.0.0.2");
  EXPECT_EQ(c.control.ToString(), "127.0.0.2:41006");
  EXPECT_EQ(c.robotd_arms[1], (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(c.max_age, 0.05);
  EXPECT_DOUBLE_EQ(c.setpoint_timeout, 0.04);
  EXPECT_DOUBLE_EQ(c.state_timeout, 0.025);
  EXPECT_DOUBLE_EQ(c.hub_rate, 500);
  EXPECT_DOUBLE_EQ(c.faults.loss, 0.1);
  EXPECT_DOUBLE_EQ(c.faults.jitter, 0.005);
  EXPECT_DOUBLE_EQ(c.faults.duplication, 0.01);
  EXPECT_DOUBLE_EQ(c.faults.reordering, 0.02);
  EXPECT_EQ(c.faults.seed, 7u);
  EXPECT_DOUBLE_EQ(c.startup_timeout, 12);
  EXPECT_EQ(c.peer_map().DriverOf(2), 1);
}

TEST(ProcessConfig, BadFilesAreErrorsNamingTheKey) {
  EXPECT_NE(ErrorOf("[ports]\nwrold = 4\n").find("ports.wrold: unknown key"), std::string::npos);
  EXPECT_NE(ErrorOf("[port]\nworld = 4\n").find("port: unknown section"), std::string::npos);
  EXPECT_NE(ErrorOf("[ports]\nworld = 70000\n").find("ports.world"), std::string::npos);
  EXPECT_NE(ErrorOf("[ports]\nworld = \"x\"\n").find("ports.world"), std::string::npos);
  EXPECT_NE(ErrorOf("[faults]\nloss = 1.5\n").find("faults.loss"), std::string::npos);
  EXPECT_NE(ErrorOf("[hub]\nrate_hz = nan\n").find("hub.rate_hz"), std::string::npos);
  EXPECT_NE(ErrorOf("[robotd]\narms = [[0, 1, 2], [3]]\n").find("robotd.arms"), std::string::npos);
  EXPECT_NE(ErrorOf("[robotd]\narms = [[0], [1], [2, 3]]\n").find("ports.robotd"), std::string::npos);
  EXPECT_NE(ErrorOf("[ports]\nhub = 47200\n").find("given twice"), std::string::npos);
  EXPECT_NE(ErrorOf("[ports\nworld = 1\n").find("line 1"), std::string::npos);
  EXPECT_NE(ErrorOf("network = 3\n").find("network"), std::string::npos);
  EXPECT_THROW(ReadProcessConfig("/nonexistent/dexmpc.toml"), InputError);
}

// A key file beside the config (mode as given), its path relative to the config's folder.
std::string KeyFile(const char* name, mode_t mode) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f\n";
  chmod(path.c_str(), mode);
  return path.filename().string();
}

// Per-process hosts; addresses that are neither loopback nor a host name are refused unless
// allowed; a set that names a non-loopback address is authenticated and needs its key file, which
// must be its owner's only.
TEST(ProcessConfig, HostsAddressesAndTheKeyFile) {
  const ProcessConfig loopback;
  EXPECT_FALSE(loopback.key.has_value());  // the default set: unauthenticated
  const std::string key = KeyFile(("dexmpc_lab_" + std::to_string(getpid()) + ".key").c_str(), 0600);
  const ProcessConfig lab = ReadProcessConfig(Write(R"(
[network]
key_file = ")" + key + R"("
max_future_ms = 5
[hosts]
world = "sim-host"
robotd = ["arms-left", "arms-right"]
mocapd = "tracker"
hub = "hub"
control = "planner"
)"));
  EXPECT_EQ(lab.robotd[1].host, "arms-right");
  EXPECT_EQ(lab.control.ToString(), "planner:47205");
  ASSERT_TRUE(lab.key.has_value());
  EXPECT_EQ(lab.key->bytes[31], 31);
  EXPECT_TRUE(lab.receive_rules().key.has_value());
  EXPECT_DOUBLE_EQ(lab.receive_rules().max_future, 0.005);
  EXPECT_EQ(lab.receive_rules().peers.control(), 5);
  // a host name without a key: the set is authenticated by default
  EXPECT_NE(ErrorOf("[hosts]\nhub = \"hub\"\n").find("network.key_file"), std::string::npos);
  EXPECT_EQ(ErrorOf("[network]\nauthenticate = false\n[hosts]\nhub = \"hub\"\n"), "");
  // numeric addresses on a network: only when allowed; the wildcard never
  EXPECT_NE(ErrorOf("[network]\nauthenticate = false\n[hosts]\nhub = \"192.168.1.4\"\n").find("allow_any_address"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("[network]\nauthenticate = false\nallow_any_address = true\n[hosts]\nhub = \"192.168.1.4\"\n"), "");
  EXPECT_NE(ErrorOf("[network]\nhost = \"0.0.0.0\"\nallow_any_address = true\nauthenticate = false\n").find("wildcard"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[hosts]\nrobotd = [\"a\"]\n").find("hosts.robotd"), std::string::npos);
  // a key file others can read: refused, naming the key and its file
  const std::string shared = KeyFile(("dexmpc_shared_" + std::to_string(getpid()) + ".key").c_str(), 0644);
  const std::string error = ErrorOf("[network]\nkey_file = \"" + shared + "\"\n");
  EXPECT_NE(error.find("network.key_file"), std::string::npos) << error;
  EXPECT_NE(error.find(shared + ": the key file is readable or writable by its group or others"), std::string::npos) << error;
}

// The drivers' limits: the defaults are the in-process plant's (the same struct), every key is
// read in its unit, and a range without room inside its margin or a limit out of bounds is refused.
TEST(ProcessConfig, ReadsTheDriversLimits) {
  EXPECT_EQ(ProcessConfig{}.limits.torque_limit, CommandLimitSettings{}.torque_limit);
  const ProcessConfig c = ReadProcessConfig(Write(
      "[limits]\nyaw_range_deg = [-45, 45]\nthigh_range_deg = [-10, 100]\nshin_range_deg = [40, 150]\n"
      "range_margin_rad = 0.03\nslew_rate_rad_s = 5\ntorque_limit_nm = 0.8\nvelocity_limit_rad_s = 6\n"));
  EXPECT_NEAR(c.limits.position_low[0], -45 * kDegree, 1e-12);
  EXPECT_NEAR(c.limits.position_high[2], 150 * kDegree, 1e-12);
  EXPECT_EQ(c.limits.range_margin, 0.03);
  EXPECT_EQ(c.limits.slew_rate, 5);
  EXPECT_EQ(c.limits.torque_limit, 0.8);
  EXPECT_EQ(c.limits.velocity_limit, 6);
  EXPECT_NE(ErrorOf("[limits]\ntorque_limit_nm = 6000\n").find("limits.torque_limit_nm"), std::string::npos);
  EXPECT_NE(ErrorOf("[limits]\nyaw_range_deg = 90\n").find("limits.yaw_range_deg"), std::string::npos);
  EXPECT_NE(ErrorOf("[limits]\nshin_range_deg = [100, 101]\nrange_margin_rad = 0.02\n").find("range_margin"), std::string::npos);
  EXPECT_NE(ErrorOf("[limits]\ntorque_limit = 1\n").find("torque_limit"), std::string::npos);  // no unit: unknown
}

}  // namespace
}  // namespace dexmpc
