// The sweep machinery end to end: `dexmpc sweep` runs short experiments as separate processes
// through GNU parallel and gathers them; a crashed job is a failed row; the same seed gives the
// same table; the Slurm script submits the same job list.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dexmpc/sweep/sweep_jobs.h"
#include "../common/dexmpc_program.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string& kDexmpc = testing::kDexmpcProgram;

std::string Read(const fs::path& p) { return testing::ReadText(p); }

std::vector<std::string> Lines(const fs::path& p) {
  std::istringstream s(Read(p));
  std::vector<std::string> lines;
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

int Shell(const std::string& command) { return std::system(command.c_str()); }

class SweepCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::TestTempPath("sweep_command");
    fs::remove_all(root_);
    fs::create_directories(root_);
    spec_ = (root_ / "small.toml").string();
    // three short runs: a large planner latency keeps them quick (not a test of control)
    std::ofstream(spec_) << "experiment = \"lift-drop\"\nruns = 3\nseed = 40\ntimeout_s = 600\n"
                            "args = [\"--threads\", \"1\", \"--latency\", \"0.05\", \"--hidden-errors\", \"none\"]\n"
                            "[parameters]\nobject_mass_kg = [0.15, 0.3]\nmocap_noise_mm = [0, 0.5]\n";
  }
  fs::path root_;
  std::string spec_;
};

TEST_F(SweepCommandTest, CrashedJobIsAFailedRowAndTheSameSeedGivesTheSameTable) {
  const fs::path a = root_ / "a", b = root_ / "b";
  ASSERT_EQ(Shell(kDexmpc + " sweep " + ShellQuote(spec_) + " --out " + ShellQuote(a.string()) + " --jobs 2"), 0);
  const std::vector<std::string> table_a = Lines(a / "sweep.csv");
  ASSERT_EQ(table_a.size(), 4u);  // a header and a row per job
  EXPECT_THAT(table_a[0], HasSubstr("run,seed,status,passed,mocap_noise_mm,object_mass_kg"));
  for (int run = 0; run < 3; ++run) {
    EXPECT_TRUE(fs::exists(a / RunDirectory(run) / "run.csv"));
    EXPECT_THAT(table_a[run + 1], ::testing::MatchesRegex("^" + std::to_string(run) + "," + std::to_string(40 + run) +
                                                          ",(passed,1|failed,0),.*"));
  }
  EXPECT_TRUE(fs::exists(a / "sweep.md"));
  EXPECT_GT(fs::file_size(a / "sweep.png"), 1000u);

  // the same spec again, through another engine's steps, with run 1 crashing
  ASSERT_EQ(Shell(kDexmpc + " sweep " + ShellQuote(spec_) + " --out " + ShellQuote(b.string()) + " --prepare-only"), 0);
  std::vector<std::string> jobs = Lines(b / "jobs.txt");
  ASSERT_EQ(jobs.size(), 3u);
  const std::string program = ShellQuote(kDexmpc);
  const size_t at = jobs[1].find(program);
  ASSERT_NE(at, std::string::npos) << jobs[1];
  jobs[1].replace(at, program.size(), "sh -c 'kill -SEGV $$'");
  {
    std::ofstream out(b / "jobs.txt");
    for (const std::string& j : jobs) out << j << "\n";
  }
  ASSERT_EQ(Shell("parallel --will-cite --jobs 2 < " + ShellQuote((b / "jobs.txt").string())), 0);
  ASSERT_EQ(Shell(kDexmpc + " sweep --gather " + ShellQuote(b.string()) + " --no-plots"), 0);
  const std::vector<std::string> table_b = Lines(b / "sweep.csv");
  ASSERT_EQ(table_b.size(), 4u);
  EXPECT_EQ(table_b[0], table_a[0]);
  EXPECT_EQ(table_b[1], table_a[1]);
  EXPECT_THAT(table_b[2], ::testing::StartsWith("1,41,crashed,0,"));
  EXPECT_EQ(table_b[3], table_a[3]);
  EXPECT_THAT(Read(b / "sweep.md"), HasSubstr("| 1 | 41 | crashed |"));
  EXPECT_THAT(Read(b / "sweep.md"), HasSubstr("exit status 139"));
}

TEST_F(SweepCommandTest, SlurmScriptSubmitsTheJobListAndItsTasksRunALine) {
  // a stand-in sbatch that records its arguments and answers with a job id
  const fs::path bin = root_ / "bin", out = root_ / "slurm";
  fs::create_directories(bin);
  std::ofstream(bin / "sbatch") << "#!/bin/sh\necho \"$@\" >> " << ShellQuote((root_ / "sbatch.log").string())
                                << "\necho 4242\n";
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  const std::string script = std::string(DEXMPC_SOURCE_DIR) + "/scripts/sweep_slurm.sh";
  const std::string env = "PATH=" + ShellQuote(bin.string()) + ":$PATH DEXMPC=" + ShellQuote(kDexmpc) + " ";
  ASSERT_EQ(Shell(env + "bash " + ShellQuote(script) + " " + ShellQuote(spec_) + " " + ShellQuote(out.string()) +
                  " --partition=test > /dev/null"),
            0);
  const std::vector<std::string> calls = Lines(root_ / "sbatch.log");
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_THAT(calls[0], HasSubstr("--array=1-3%50"));
  EXPECT_THAT(calls[0], HasSubstr("--partition=test"));
  EXPECT_THAT(calls[0], HasSubstr("--task " + out.string()));
  EXPECT_THAT(calls[1], HasSubstr("--dependency=afterany:4242"));
  EXPECT_THAT(calls[1], HasSubstr("sweep --gather"));
  EXPECT_EQ(Lines(out / "jobs.txt").size(), 3u);
  // Slurm's task 3 runs line 3: run 2 (made to crash here, to keep the test short)
  std::vector<std::string> jobs = Lines(out / "jobs.txt");
  const std::string program = ShellQuote(kDexmpc);
  jobs[2].replace(jobs[2].find(program), program.size(), "sh -c 'exit 3'");
  {
    std::ofstream o(out / "jobs.txt");
    for (const std::string& j : jobs) o << j << "\n";
  }
  EXPECT_EQ(Shell("SLURM_ARRAY_TASK_ID=3 bash " + ShellQuote(script) + " --task " + ShellQuote(out.string())), 0);
  EXPECT_EQ(Read(out / RunDirectory(2) / "exit_code"), "3\n");
  EXPECT_FALSE(fs::exists(out / RunDirectory(0) / "exit_code"));
}

}  // namespace
}  // namespace dexmpc
