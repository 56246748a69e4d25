// A sweep stopped half-way (Ctrl-C to its process group, or SIGTERM to `dexmpc sweep` alone)
// stops its jobs and exits non-zero; `--resume` then runs only the runs without an exit status,
// and a fresh sweep in the directory of an earlier one never gathers the earlier runs. A directory
// of another spec is refused, and so are args that no run accepts, before any job starts. Tiny
// runs: a 0.3 s experiment file.
#include <sys/stat.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dexmpc/processes/child_process.h"
#include "dexmpc/processes/process_clock.h"
#include "../common/dexmpc_program.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;


// A file of run `run`'s directory.
fs::path RunFile(const fs::path& out, int run, const char* name) {
  char dir[32];
  std::snprintf(dir, sizeof dir, "runs/%04d", run);
  return out / dir / name;
}

// When a file was last written (ns), or -1 when it does not exist.
long long Written(const fs::path& file) {
  struct stat s;
  if (stat(file.c_str(), &s) != 0) return -1;
  return s.st_mtim.tv_sec * 1000000000LL + s.st_mtim.tv_nsec;
}

// The runs with an exit status written at `since` (ns) or later.
int CountExitCodes(const fs::path& out, int runs, long long since = 0) {
  int n = 0;
  for (int run = 0; run < runs; ++run) n += Written(RunFile(out, run, "exit_code")) >= since;
  return n;
}

class SweepResume : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::TestTempPath("sweep_resume");
    fs::remove_all(root_);
    fs::create_directories(root_);
    std::ofstream(root_ / "tiny.toml") << "name = \"tiny\"\ndescription = \"a short lift\"\ntask = \"" << DEXMPC_SOURCE_DIR
                                       << "/models/phantom_lift/task.xml\"\nduration = 0.3\n"
                                          "[[event]]\nkind = \"target\"\nat = 0.0\ntext = \"up\"\n"
                                          "[[figure]]\nname = \"error_rms_mm\"\nmeasure = \"rms\"\nerror = \"height\"\nfrom = 0.0\n";
    spec_ = Spec("six.toml", kRuns, "");
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string Spec(const std::string& name, int runs, const std::string& extra_args) {
    std::ofstream(root_ / name) << "experiment = \"" << (root_ / "tiny.toml").string() << "\"\nruns = " << runs
                                << "\nseed = 3\ntimeout_s = 600\nargs = [\"--threads\", \"1\", \"--hidden-errors\", \"none\""
                                << extra_args << "]\n";
    return (root_ / name).string();
  }

  // `dexmpc sweep` in a process group of its own, one job at a time.
  std::vector<std::string> Sweep(const std::string& spec, const fs::path& out, bool resume) {
    std::vector<std::string> argv = {"setsid", testing::kDexmpcProgram, "sweep", spec, "--out", out.string(), "--jobs", "1", "--no-plots"};
    if (resume) argv.push_back("--resume");
    return argv;
  }

  // Starts a sweep and stops it once `done` runs have ended; returns its exit status.
  int StopAfter(const fs::path& out, int done, bool whole_group) {
    std::ofstream(root_ / "start");  // this sweep's runs end after this file was written
    const long long start = Written(root_ / "start");
    ChildProcess sweep("sweep", Sweep(spec_, out, false), (root_ / "stopped.txt").string());
    for (const double give_up = MonotonicNow() + 120;
         CountExitCodes(out, kRuns, start) < done && MonotonicNow() < give_up;) {
      if (!sweep.Running()) break;
      SleepUntil(MonotonicNow() + 0.02);
    }
    EXPECT_GE(CountExitCodes(out, kRuns, start), done) << TailOf((root_ / "stopped.txt").string(), 5);
    if (whole_group) {
      kill(-sweep.pid(), SIGINT);  // Ctrl-C: the terminal signals the whole foreground group
    } else {
      sweep.Signal(SIGTERM);  // `dexmpc sweep` alone: it stops its jobs itself
    }
    EXPECT_TRUE(sweep.Wait(60));
    return sweep.status();
  }

  static constexpr int kRuns = 6;
  fs::path root_;
  std::string spec_;
};

TEST_F(SweepResume, AStoppedSweepResumesOnlyItsMissingRuns) {
  for (const bool whole_group : {true, false}) {
    const fs::path out = root_ / (whole_group ? "ctrl_c" : "sigterm");
    const int status = StopAfter(out, 2, whole_group);
    EXPECT_EQ(status, 128 + (whole_group ? SIGINT : SIGTERM)) << TailOf((root_ / "stopped.txt").string(), 5);
    const int ended = CountExitCodes(out, kRuns);
    ASSERT_GE(ended, 2);
    ASSERT_LT(ended, kRuns) << "the jobs kept running after the stop";
    EXPECT_THAT(testing::ReadText(root_ / "stopped.txt"), HasSubstr("--resume"));
    // the runs that ended: their output must not be written again
    std::vector<long long> before(kRuns, -1);
    for (int run = 0; run < kRuns; ++run) {
      if (fs::exists(RunFile(out, run, "exit_code"))) before[run] = Written(RunFile(out, run, "output.txt"));
    }
    ChildProcess resumed("resume", Sweep(spec_, out, true), (root_ / "resumed.txt").string());
    ASSERT_TRUE(resumed.Wait(300));
    ASSERT_EQ(resumed.status(), 0) << TailOf((root_ / "resumed.txt").string(), 5);
    EXPECT_EQ(CountExitCodes(out, kRuns), kRuns);
    for (int run = 0; run < kRuns; ++run) {
      if (before[run] >= 0) {
        EXPECT_EQ(Written(RunFile(out, run, "output.txt")), before[run]) << "run " << run << " ran again";
      }
    }
    EXPECT_THAT(testing::ReadText(root_ / "resumed.txt"), HasSubstr("6 of 6 runs passed"));
  }
}

TEST_F(SweepResume, AFreshSweepNeverGathersAnEarlierOnesRuns) {
  const fs::path out = root_ / "twice";
  ChildProcess first("sweep", Sweep(spec_, out, false), (root_ / "first.txt").string());
  ASSERT_TRUE(first.Wait(300));
  ASSERT_EQ(first.status(), 0) << TailOf((root_ / "first.txt").string(), 5);
  StopAfter(out, 2, true);
  const std::string table = testing::ReadText(out / "sweep.csv");
  EXPECT_THAT(table, HasSubstr("not run")) << table;  // the first sweep's runs are gone
}

TEST_F(SweepResume, AnotherSpecsDirectoryAndBadArgsAreRefusedBeforeAnyJob) {
  const fs::path out = root_ / "refused";
  ChildProcess first("sweep", Sweep(Spec("two.toml", 2, ""), out, false), (root_ / "two.txt").string());
  ASSERT_TRUE(first.Wait(300));
  ASSERT_EQ(first.status(), 0);
  ChildProcess other("sweep", Sweep(spec_, out, false), (root_ / "other.txt").string());
  ASSERT_TRUE(other.Wait(60));
  EXPECT_NE(other.status(), 0);
  EXPECT_THAT(testing::ReadText(root_ / "other.txt"), HasSubstr((out / "spec_hash").string() + ": this directory holds the runs of another spec"));
  EXPECT_EQ(CountExitCodes(out, 2), 2);  // the earlier runs are left alone

  const fs::path bad_out = root_ / "bad_args";
  ChildProcess bad("sweep", Sweep(Spec("bad.toml", 2, ", \"--no-such-flag\""), bad_out, false), (root_ / "bad.txt").string());
  ASSERT_TRUE(bad.Wait(60));
  EXPECT_NE(bad.status(), 0);
  const std::string said = testing::ReadText(root_ / "bad.txt");
  EXPECT_THAT(said, HasSubstr("bad.toml: args: the first run does not start with them"));
  EXPECT_THAT(said, HasSubstr("--no-such-flag"));
  EXPECT_EQ(CountExitCodes(bad_out, 2), 0);  // no job ran
}

}  // namespace
}  // namespace dexmpc
