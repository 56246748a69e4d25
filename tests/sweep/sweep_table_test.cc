#include "dexmpc/sweep/sweep_table.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/sweep/sweep_jobs.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A sweep directory with one run of each fate, one per test (ctest runs them in parallel).
class SweepTableTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TestTempPath("sweep_table");
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "draws.csv") << "run,seed,object_mass_kg\n0,10,0.1\n1,11,0.2\n2,12,0.3\n3,13,0.4\n4,14,0.25\n5,15,0.35\n";
    Run(0, "0", R"({"experiment": "lift-drop", "hold1_rms_mm": 1.5, "settle_s": null, "never_dropped": true, "error_rms_mm": 1.5, "passed": true})");
    Run(1, "0", R"({"experiment": "lift-drop", "hold1_rms_mm": 70, "never_dropped": false, "error_rms_mm": 70, "passed": false})");
    Run(2, "139", nullptr);                           // killed by a signal
    Run(3, "124", nullptr);                           // the timeout
    Run(5, "0", "{\"experiment\": \"lift-drop\", ");  // a truncated summary
    // run 4 never ran
    std::ofstream(dir_ / RunDirectory(2) / "output.txt") << "planning...\ndexmpc: world.xml: <body>: bad | thing\n";
  }
  void Run(int run, const char* code, const char* summary) {
    const fs::path d = dir_ / RunDirectory(run);
    fs::create_directories(d);
    std::ofstream(d / "exit_code") << code << "\n";
    if (summary) std::ofstream(d / "summary.json") << summary;
  }
  std::string Read(const fs::path& p) {
    std::stringstream s;
    s << std::ifstream(p).rdbuf();
    return s.str();
  }
  fs::path dir_;
};

TEST_F(SweepTableTest, EveryRunIsARowWithItsFate) {
  const SweepTable table = GatherSweep(dir_.string());
  EXPECT_EQ(table.experiment, "lift-drop");
  ASSERT_EQ(table.rows.size(), 6u);
  EXPECT_EQ(table.parameters, (std::vector<std::string>{"object_mass_kg"}));
  EXPECT_EQ(table.rows[0].status, RunStatus::kPassed);
  EXPECT_EQ(table.rows[1].status, RunStatus::kFailed);
  EXPECT_EQ(table.rows[2].status, RunStatus::kCrashed);
  EXPECT_THAT(table.rows[2].problem, HasSubstr("exit status 139"));
  EXPECT_THAT(table.rows[2].problem, HasSubstr("bad / thing"));  // no '|' to break the markdown
  EXPECT_EQ(table.rows[3].status, RunStatus::kTimedOut);
  EXPECT_EQ(table.rows[4].status, RunStatus::kNotRun);
  EXPECT_EQ(table.rows[5].status, RunStatus::kCrashed);
  EXPECT_THAT(table.rows[5].problem, HasSubstr("summary.json"));
  EXPECT_EQ(table.rows[3].seed, 13u);
  EXPECT_EQ(table.rows[3].draws, (std::vector<double>{0.4}));
  EXPECT_EQ(table.rows[0].figures.at("hold1_rms_mm"), 1.5);
  EXPECT_EQ(table.rows[0].figures.at("never_dropped"), 1);
  EXPECT_TRUE(std::isnan(table.rows[0].figures.at("settle_s")));
  EXPECT_EQ(table.Count(RunStatus::kPassed), 1);
  EXPECT_DOUBLE_EQ(table.success_rate(), 1.0 / 6);
}

TEST_F(SweepTableTest, CsvAndMarkdownCountFailedRuns) {
  const SweepTable table = GatherSweep(dir_.string());
  WriteSweepCsv(table, (dir_ / "sweep.csv").string());
  WriteSweepMarkdown(table, (dir_ / "sweep.md").string());
  std::istringstream csv(Read(dir_ / "sweep.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "run,seed,status,passed,object_mass_kg,error_rms_mm,hold1_rms_mm,never_dropped,settle_s");
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0], "0,10,passed,1,0.1,1.5,1.5,1,");
  EXPECT_EQ(rows[2], "2,12,crashed,0,0.3,,,,");
  EXPECT_EQ(rows[3], "3,13,timeout,0,0.4,,,,");
  EXPECT_EQ(rows[4], "4,14,not run,0,0.25,,,,");
  const std::string md = Read(dir_ / "sweep.md");
  EXPECT_THAT(md, HasSubstr("| 6 | 1 | 1 | 2 | 1 | 1 | 16.7% |"));
  EXPECT_THAT(md, HasSubstr("## object_mass_kg"));
  EXPECT_THAT(md, HasSubstr("| 0.1 - 0.175 | 1 | 1/1 |"));
  EXPECT_THAT(md, HasSubstr("| 3 | 13 | timeout |"));
}

TEST_F(SweepTableTest, ABadDrawsFileIsAnError) {
  std::ofstream(dir_ / "draws.csv") << "run,seed,object_mass_kg\n0,10\n";
  try {
    GatherSweep(dir_.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.file(), HasSubstr("draws.csv"));
    EXPECT_EQ(e.element(), "line 2");
  }
  std::ofstream(dir_ / "draws.csv") << "run,seed,m\nzero,10,0.1\n";
  EXPECT_THROW(GatherSweep(dir_.string()), InputError);
  EXPECT_THROW(GatherSweep((dir_ / "nowhere").string()), InputError);
}

}  // namespace
}  // namespace dexmpc
