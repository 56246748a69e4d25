// The built-in experiments run from their files through the command line (`dexmpc experiment NAME
// --hidden-errors none`, lockstep, seed 1, one planner thread, which gives the bits of two, and
// no plan blending) give the summaries recorded in tests/experiments/golden/NAME.json, every
// figure to the bit. They were recorded from the paper's experiments when those were C++ classes,
// so the files were shown to run the same experiments (move-bases' was recorded again when it
// became a file: the class re-applied the bases' final pose for 10 ms after the move, and each
// application re-ran mj_forward, which moves MuJoCo's warm start; seeds 1-6 pass either way,
// docs/experiment-format.md); and again whenever a change to the controller moves the bits
// (docs/history.md lists those changes). The
// files' summaries
// add `checks` and, for track, the height's maximum that its thresholds judge.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/temp_path.h"

namespace dexmpc {
namespace {

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  return in ? nlohmann::json::parse(in) : nlohmann::json::object();
}

class BuiltInExperiment : public ::testing::TestWithParam<std::string> {};

TEST_P(BuiltInExperiment, GivesItsRecordedSummary) {
  const std::string name = GetParam();
  const std::filesystem::path log = testing::TestTempPath("builtin");
  std::filesystem::remove_all(log);
  const std::string command = std::string(DEXMPC_BINARY_DIR) + "/dexmpc experiment " + name +
                              " --hidden-errors none --threads 1 --plan-blend 0 --no-report --log " + log.string() + " > " +
                              log.string() + ".out 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const nlohmann::json summary = ReadJson(log / "summary.json");
  const nlohmann::json golden = ReadJson(std::filesystem::path(DEXMPC_SOURCE_DIR) / "tests/experiments/golden" / (name + ".json"));
  ASSERT_FALSE(golden.empty());
  for (const auto& [key, value] : golden.items()) {
    ASSERT_TRUE(summary.contains(key)) << key << " missing from " << summary.dump();
    if (value.is_number_float()) {
      // lockstep runs repeat to the bit; the margin only absorbs the JSON's printing
      EXPECT_NEAR(summary[key].get<double>(), value.get<double>(), 1e-12 * std::max(1.0, std::abs(value.get<double>())))
          << name << ": " << key;
    } else {
      EXPECT_EQ(summary[key], value) << name << ": " << key;
    }
  }
  EXPECT_TRUE(summary["checks"].is_object());
  std::filesystem::remove_all(log);
  std::filesystem::remove(log.string() + ".out");
}

// --set EVENT.KEY=VALUE: a malformed one, and one for an event the experiment does not have, stop
// the command before the run with a message that says what is wrong.
TEST(ExperimentCommand, RefusesBadEventSettings) {
  const auto run = [](const std::string& set, const std::string& expected) {
    const std::filesystem::path out = testing::TestTempPath("set", ".out");
    const std::string command = std::string(DEXMPC_BINARY_DIR) + "/dexmpc experiment push --no-report --log " +
                                out.string() + ".log --set '" + set + "' > " + out.string() + " 2>&1";
    EXPECT_NE(std::system(command.c_str()), 0) << command;
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(expected), std::string::npos) << set << ": " << text;
    std::filesystem::remove(out);
  };
  run("object-push.force", "is not EVENT.KEY=NUMBER");
  run("object-push.force=strong", "is not EVENT.KEY=NUMBER");
  run("shove.force=1", "event 'shove': no event has this id");
  run("object-push.force=-1", "event[0].force: must be a finite number");
}

INSTANTIATE_TEST_SUITE_P(Files, BuiltInExperiment, ::testing::Values("lift-drop", "track", "move-bases", "push"),
                         [](const auto& info) {
                           std::string n = info.param;
                           n.erase(std::remove(n.begin(), n.end(), '-'), n.end());
                           return n;
                         });

}  // namespace
}  // namespace dexmpc
