// Every process exits non-zero with a clear message on a bad config or a port in use.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/processes/udp_link.h"

namespace dexmpc {
namespace {

const std::string kDexmpc = std::string(DEXMPC_BINARY_DIR) + "/dexmpc";

// Runs a command (bounded); its exit status and its output.
int RunDexmpc(const std::string& args, std::string* output) {
  const std::string command = "timeout 60 " + kDexmpc + " " + args + " 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  char buffer[512];
  output->clear();
  while (pipe && std::fgets(buffer, sizeof buffer, pipe)) *output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::string WriteConfig(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("dexmpc_" + name + ".toml")).string();
  std::ofstream(path) << text;
  return path;
}

TEST(ProcessErrors, ABadConfigStopsEveryProcessWithItsKey) {
  const std::string config = WriteConfig("bad", "[hub]\nrate = 1000\n");
  for (const char* process : {"world --duration 1", "robotd --arms 0,1 --duration 1", "mocapd --duration 1",
                              "hub --duration 1", "control --duration 1", "launch lift-drop"}) {
    std::string out;
    EXPECT_NE(RunDexmpc(std::string(process) + " --config " + config + " --hidden-errors none", &out), 0) << process;
    EXPECT_NE(out.find(config), std::string::npos) << process << ": " << out;
    EXPECT_NE(out.find("hub.rate: unknown key"), std::string::npos) << process << ": " << out;
  }
  std::string out;
  EXPECT_NE(RunDexmpc("robotd --arms 0,2 --hidden-errors none --duration 1", &out), 0);
  EXPECT_NE(out.find("no driver drives arms 0,2"), std::string::npos) << out;
}

TEST(ProcessErrors, APortInUseStopsTheProcessNamingIt) {
  UdpLink squatter({"127.0.0.1", 0}, {});
  const std::string port = std::to_string(squatter.port());
  const std::string config = WriteConfig("squatted", "[ports]\nworld = " + port + "\n");
  std::string out;
  EXPECT_NE(RunDexmpc("world --config " + config + " --hidden-errors none --duration 1", &out), 0);
  EXPECT_NE(out.find("127.0.0.1:" + port), std::string::npos) << out;
  EXPECT_NE(out.find("in use"), std::string::npos) << out;
}

}  // namespace
}  // namespace dexmpc
