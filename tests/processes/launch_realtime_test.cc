// The distributed system as separate processes on the loopback, in real time (label "realtime":
// run alone, never beside another test). Every run is bounded by `timeout`.
//   - lift-drop over a bad network (10 % loss and 5 ms jitter at every receiver) holds the object
//     within 1 cm RMS, the hub identifies its mass, and every process reports its loop and its
//     drops;
//   - the control process killed while it holds the object set down (6 s into lift-drop): the
//     drivers damp within 60 ms, the world stays finite; a new control process started a second
//     later runs lift-drop again from where the object stands and meets its figures. (Killed
//     while the object is lifted, the limp fingers drop it from 5 cm and it may topple, which no
//     controller of this task recovers: docs/distributed.md.)
//   - rotate-90 on the default set turns the object (the experiment's own task);
//   - a set authenticated on the loopback (a key file in its config): every datagram carries the
//     MAC and every process takes its peers' datagrams, none failing it.
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace dexmpc {
namespace {

const std::string kDexmpc = std::string(DEXMPC_BINARY_DIR) + "/dexmpc";
const std::string kConfig = std::string(DEXMPC_SOURCE_DIR) + "/configs/faulty_network.toml";

nlohmann::json Launch(const std::string& name, const std::string& extra, int* status,
                      const std::string& experiment = "lift-drop --config " + kConfig) {
  const std::string log = (std::filesystem::temp_directory_path() / ("dexmpc_launch_" + name)).string();
  std::filesystem::remove_all(log);
  const std::string command = "timeout -s INT 150 " + kDexmpc + " launch " + experiment +
                              " --hidden-errors none --no-report --log " + log + " " + extra + " > " + log + ".out 2>&1";
  *status = std::system(command.c_str());
  std::ifstream in(log + "/summary.json");
  EXPECT_TRUE(in) << command;
  return in ? nlohmann::json::parse(in) : nlohmann::json::object();
}

// rotate-90 on the default loopback set: launch runs the experiment's own task (the rotation
// task, not the lift), and the fingers turn the object as they do in one process.
TEST(Launch, TheFingersTurnTheObjectOnTheDistributedSystem) {
  int status;
  const nlohmann::json s = Launch("rotate", "", &status, "rotate-90");
  ASSERT_EQ(status, 0) << s.dump(2);
  EXPECT_TRUE(s["never_dropped"].get<bool>()) << s.dump(2);
  EXPECT_LT(s["yaw_hold_rms_deg"].get<double>(), 5.0) << s.dump(2);
}

TEST(Launch, LiftDropHoldsOverABadNetwork) {
  int status;
  const nlohmann::json s = Launch("faults", "", &status);
  ASSERT_EQ(status, 0) << s.dump(2);
  EXPECT_TRUE(s["never_dropped"].get<bool>()) << s.dump(2);
  EXPECT_LT(s["error_rms_mm"].get<double>(), 10.0) << s.dump(2);
  // every process reported; the faults were injected and counted
  for (const char* p : {"world", "robotd0", "robotd1", "mocapd", "hub", "control"}) {
    ASSERT_TRUE(s["processes"][p].is_object()) << p;
    EXPECT_GT(s["processes"][p]["loop"]["ticks"].get<uint64_t>(), 1000u) << p;
  }
  // the hub identified the held mass from the drivers' torques, as the in-process estimator does
  // (uncalibrated, the arms' own weight reads about 10 % high: docs/estimation.md)
  ASSERT_TRUE(s["identified_mass_kg"].is_number()) << s.dump(2);
  EXPECT_NEAR(s["identified_mass_kg"].get<double>(), s["object_mass_kg"].get<double>(), 0.05) << s.dump(2);
  const nlohmann::json& hub = s["processes"]["hub"];
  EXPECT_GT(hub["link"]["injected"]["lost"].get<uint64_t>(), 1000u);
  EXPECT_GT(s["processes"]["control"]["plans_sent"].get<uint64_t>(), 100u);
  // A stale period starts when the control process has had no state from the hub for 20 ms (the
  // config's state_timeout). The injected loss alone makes one about once in 1e20 windows; what
  // makes them is the host, a shared 2-core machine that stalls one of six processes for 20-40 ms
  // (CI saw up to 9 in the run's 600 windows), and the drivers bridge each on the last plan. A
  // control process that does not keep up with the hub goes stale in most windows: at most 5 %.
  const nlohmann::json& control = s["processes"]["control"];
  const uint64_t windows = control["loop"]["ticks"].get<uint64_t>() / 20;
  EXPECT_LE(control["stale_periods"].get<uint64_t>(), windows / 20) << control.dump(2);
}

TEST(Launch, AKilledControllerIsDampedAndARestartedOneLiftsAgain) {
  int status;
  const nlohmann::json s = Launch("restart", "--kill-control-at 6 --restart-control-after 1", &status);
  ASSERT_EQ(status, 0) << s.dump(2);
  const nlohmann::json& killed = s["control_killed"];
  ASSERT_TRUE(killed.is_object()) << s.dump(2);
  EXPECT_TRUE(killed["every_driver_damped"].get<bool>()) << killed.dump(2);
  EXPECT_LT(killed["damped_within_ms"].get<double>(), 60.0) << killed.dump(2);
  EXPECT_TRUE(s["processes"]["world"]["state_finite"].get<bool>());
  // the new controller's run (the summary's figures): the drivers saw it as a restarted sender,
  // and it lifted the object again and held it
  EXPECT_GE(s["processes"]["robotd0"]["receive"]["restarts"].get<uint64_t>(), 1u);
  EXPECT_TRUE(s["never_dropped"].get<bool>()) << s.dump(2);
  EXPECT_LT(s["error_rms_mm"].get<double>(), 10.0) << s.dump(2);
}

// Ctrl-C (SIGINT to launch) stops every process cleanly: each writes its report, and launch says
// why it stopped and exits 130.
TEST(Launch, SigintStopsEveryProcessCleanly) {
  const std::string log = (std::filesystem::temp_directory_path() / "dexmpc_launch_sigint").string();
  std::filesystem::remove_all(log);
  const std::string command = "(timeout 120 " + kDexmpc + " launch lift-drop --config " + kConfig +
                              " --hidden-errors none --no-report --log " + log + " > " + log +
                              ".out 2>&1 & pid=$!; sleep 6; kill -INT $pid; wait $pid; exit $?)";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::ifstream in(log + "/summary.json");
  ASSERT_TRUE(in);
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["failure"], "stopped by a signal");
  for (const char* p : {"world", "robotd0", "robotd1", "mocapd", "hub", "control"}) {
    EXPECT_TRUE(s["processes"][p].is_object()) << p << " wrote no report";
  }
}

TEST(Launch, AnAuthenticatedSetRunsOnItsKey) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dexmpc_launch_keyed";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "lab.key") << "5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a5a\n";
  chmod((dir / "lab.key").c_str(), 0600);
  std::ofstream(dir / "keyed.toml") << "[network]\nkey_file = \"lab.key\"\n";
  const std::string log = (dir / "log").string();
  // 6 s of lift-drop, then Ctrl-C: every process has run on the key by then
  const std::string command = "(timeout -s INT 150 " + kDexmpc + " launch lift-drop --config " + (dir / "keyed.toml").string() +
                              " --hidden-errors none --no-report --log " + log + " > " + log +
                              ".out 2>&1 & pid=$!; sleep 6; kill -INT $pid; wait $pid; exit $?)";
  std::system(command.c_str());
  std::ifstream in(log + "/summary.json");
  ASSERT_TRUE(in) << command;
  const nlohmann::json s = nlohmann::json::parse(in);
  for (const char* p : {"world", "robotd0", "robotd1", "mocapd", "hub", "control"}) {
    const nlohmann::json& receive = s["processes"][p]["receive"];
    ASSERT_TRUE(receive.is_object()) << p << " wrote no report";
    EXPECT_GT(receive["accepted"].get<uint64_t>(), 1000u) << p;
    EXPECT_EQ(receive["malformed"].get<uint64_t>(), 0u) << p << ": " << receive.dump();
  }
}

}  // namespace
}  // namespace dexmpc
