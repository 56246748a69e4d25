// Nothing is lost when a run is stopped: `dexmpc experiment` and `run` signalled mid-run (SIGINT
// as Ctrl-C sends it, SIGTERM as a scheduler does) end their logs on whole rows, the experiment's
// summary.json says "interrupted", and the exit status is 128 + the signal; a log that cannot be
// written (a full disk: /dev/full) is an error naming the file, never "targets met".
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dexmpc/processes/child_process.h"
#include "dexmpc/processes/process_clock.h"
#include "../common/dexmpc_program.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;


// Every line of a CSV file ends with a newline and has the header's number of fields.
void ExpectWholeRows(const fs::path& csv) {
  const std::string text = testing::ReadText(csv);
  ASSERT_FALSE(text.empty()) << csv;
  EXPECT_EQ(text.back(), '\n') << csv << " ends mid-row";
  std::istringstream lines(text);
  std::string header;
  std::getline(lines, header);
  const auto fields = [](const std::string& line) {
    int n = 1;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) ++n;
    }
    return n;
  };
  int row = 0;
  for (std::string line; std::getline(lines, line); ++row) ASSERT_EQ(fields(line), fields(header)) << csv << " row " << row;
}

// Waits (bounded) until the run's csv holds more than `bytes` bytes.
bool WaitForBytes(ChildProcess* p, const fs::path& csv, size_t bytes) {
  for (const double give_up = MonotonicNow() + 120; MonotonicNow() < give_up;) {
    std::error_code error;
    if (fs::exists(csv, error) && fs::file_size(csv, error) > bytes) return true;
    if (!p->Running()) return false;
    SleepUntil(MonotonicNow() + 0.02);
  }
  return false;
}

struct Stop {
  const char* command;
  int signal;
};

class StoppedCommand : public ::testing::TestWithParam<Stop> {};

TEST_P(StoppedCommand, LeavesWholeLogsAndSaysSo) {
  const Stop stop = GetParam();
  const fs::path log = testing::TestTempPath("stopped");
  fs::remove_all(log);
  const bool experiment = std::string(stop.command) == "experiment";
  std::vector<std::string> argv = {testing::kDexmpcProgram, stop.command};
  if (experiment) {
    argv.insert(argv.end(), {"lift-drop", "--no-report"});
  } else {
    argv.insert(argv.end(), {std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml", "--duration", "12"});
  }
  argv.insert(argv.end(), {"--hidden-errors", "none", "--threads", "1", "--log", log.string()});
  const std::string output = log.string() + ".out";
  ChildProcess p("dexmpc", argv, output);
  // past the first 4 KiB that stdio flushes: the file has been cut at a buffer's end before
  ASSERT_TRUE(WaitForBytes(&p, log / "run.csv", 8192)) << TailOf(output, 10);
  p.Signal(stop.signal);
  ASSERT_TRUE(p.Wait(60)) << "still running after the signal";
  EXPECT_EQ(p.status(), 128 + stop.signal) << TailOf(output, 10);
  for (const char* csv : {"run.csv", "plans.csv", "planner.csv", "events.csv"}) ExpectWholeRows(log / csv);
  const std::string said = testing::ReadText(output);
  EXPECT_THAT(said, HasSubstr("interrupted"));
  EXPECT_THAT(said, Not(HasSubstr("targets met")));
  if (experiment) {
    const nlohmann::json summary = nlohmann::json::parse(testing::ReadText(log / "summary.json"));
    EXPECT_EQ(summary.value("interrupted", false), true);
    EXPECT_EQ(summary.value("passed", true), false);
  }
  fs::remove_all(log);
  fs::remove(output);
}

INSTANTIATE_TEST_SUITE_P(Signals, StoppedCommand,
                         ::testing::Values(Stop{"experiment", SIGINT}, Stop{"experiment", SIGTERM},
                                           Stop{"run", SIGTERM}),
                         [](const auto& info) {
                           return std::string(info.param.command) + (info.param.signal == SIGINT ? "_sigint" : "_sigterm");
                         });

TEST(FullDisk, AFailedWriteNamesTheFileAndMeetsNoTarget) {
  const fs::path log = testing::TestTempPath("full_disk");
  fs::remove_all(log);
  fs::create_directories(log);
  fs::create_symlink("/dev/full", log / "run.csv");  // every write to it fails: no space left
  const std::string output = log.string() + ".out";
  ChildProcess p("dexmpc",
                 {testing::kDexmpcProgram, "experiment", "lift-drop", "--no-report", "--hidden-errors", "none", "--threads", "1",
                  "--log", log.string()},
                 output);
  ASSERT_TRUE(p.Wait(300));
  EXPECT_NE(p.status(), 0);
  const std::string said = testing::ReadText(output);
  EXPECT_THAT(said, HasSubstr((log / "run.csv").string() + ": write failed: No space left on device"));
  EXPECT_THAT(said, Not(HasSubstr("targets met")));
  fs::remove_all(log);
  fs::remove(output);
}

}  // namespace
}  // namespace dexmpc
