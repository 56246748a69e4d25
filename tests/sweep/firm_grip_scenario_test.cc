// The firm planned grip (the lift task's fingertip weight 3, 0.8 of the plan's contact torques fed
// forward: docs/robot.md) against a slow planner: the first 12 draws of
// sweeps/slow-planner-lift-drop.toml (the margin sweeps' ranges, 32-40 ms of planner latency),
// each a lockstep `dexmpc experiment` through `dexmpc sweep`. A loose grip (weight 1, all of the
// contact torques) holds 8 of these 12, the firm grip all 12.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "../common/temp_path.h"
#include "dexmpc/sweep/sweep_jobs.h"
#include "dexmpc/sweep/sweep_table.h"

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

  const fs::path out = root / "sweep";
  const std::string command = std::string(DEXMPC_BINARY_DIR) + "/dexmpc sweep " + ShellQuote((root / "spec.toml").string()) +
                              " --out " + ShellQuote(out.string()) + " --jobs 2 --no-plots > " +
                              ShellQuote((root / "sweep.out").string()) + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const SweepTable table = GatherSweep(out.string());
  std::string failed;
  for (const SweepRow& row : table.rows) {
    if (row.status != RunStatus::kPassed) failed += std::to_string(row.run) + " (" + RunStatusName(row.status) + ") ";
  }
  EXPECT_EQ(table.rows.size(), 12u);
  EXPECT_GE(table.Count(RunStatus::kPassed), 11) << "runs not held: " << failed << "(" << (out / "sweep.md").string() << ")";
  if (table.Count(RunStatus::kPassed) >= 11) fs::remove_all(root);
}

}  // namespace
}  // namespace dexmpc
