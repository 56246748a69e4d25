// The firm planned grip (the lift task's fingertip weight 3, 0.8 of the plan's contact torques fed
// forward: docs/robot.md) against a slow planner: the first 12 draws of
// sweeps/slow-planner-lift-drop.toml (issue 10's ranges, 32-40 ms of planner latency), each a
// lockstep `dexmpc experiment` through `dexmpc sweep`. Session 12's grip (weight 1, all of the
// contact torques) held 8 of these 12, the firm grip all 12.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "../common/temp_path.h"

namespace dexmpc {
namespace {

namespace fs = std::filesystem;

TEST(FirmGrip, ASlowPlannerHoldsElevenOfTwelveDrawnLiftDrops) {
  const fs::path root = testing::TestTempPath("firm_grip");
  fs::remove_all(root);
  fs::create_directories(root);
  std::stringstream spec;
  spec << std::ifstream(std::string(DEXMPC_SOURCE_DIR) + "/sweeps/slow-planner-lift-drop.toml").rdbuf();
  std::string text = spec.str();
  const size_t runs = text.find("runs = 30\n");
  ASSERT_NE(runs, std::string::npos) << "the spec's run count moved";
  text.replace(runs, 10, "runs = 12\n");
  std::ofstream(root / "spec.toml") << text;

  const std::string command = std::string(DEXMPC_BINARY_DIR) + "/dexmpc sweep " + (root / "spec.toml").string() +
                              " --out " + (root / "sweep").string() + " --jobs 2 --no-plots > " +
                              (root / "sweep.out").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream table(root / "sweep" / "sweep.csv");
  std::string line;
  std::getline(table, line);  // the header
  int rows = 0, held = 0;
  std::string failed;
  while (std::getline(table, line)) {
    ++rows;
    if (line.find(",passed,1,") != std::string::npos) {
      ++held;
    } else {
      failed += line.substr(0, line.find(',')) + " ";
    }
  }
  EXPECT_EQ(rows, 12);
  EXPECT_GE(held, 11) << "runs not held: " << failed << "(" << (root / "sweep" / "sweep.md").string() << ")";
  if (held >= 11) fs::remove_all(root);
}

}  // namespace
}  // namespace dexmpc
