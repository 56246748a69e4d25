// dexmpc sweep SPEC --out DIR: an experiment run many times with drawn parameters (docs/sweep.md).
// The runs are separate processes, one job per core through GNU parallel; the table is gathered
// from their directories, so a run that crashes or times out is a failed row, never a lost one.
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "apps/dexmpc/commands.h"
#include "dexmpc/core/error.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/sweep/sweep_jobs.h"
#include "dexmpc/sweep/sweep_spec.h"
#include "dexmpc/sweep/sweep_table.h"

namespace dexmpc {
namespace {

std::string ThisProgram() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) throw std::runtime_error("cannot find the dexmpc executable (/proc/self/exe)");
  path[n] = '\0';
  return path;
}

void Gather(const std::string& out, bool plots) {
  const SweepTable table = GatherSweep(out);
  WriteSweepCsv(table, out + "/sweep.csv");
  WriteSweepMarkdown(table, out + "/sweep.md");
  std::printf("%s: %d of %zu runs passed (%.1f%%): %d failed, %d crashed, %d timed out, %d not run; table in %s/sweep.md\n",
              table.experiment.c_str(), table.Count(RunStatus::kPassed), table.rows.size(), 100 * table.success_rate(),
              table.Count(RunStatus::kFailed), table.Count(RunStatus::kCrashed), table.Count(RunStatus::kTimedOut),
              table.Count(RunStatus::kNotRun), out.c_str());
  if (!plots) return;
  const std::string command = "/usr/bin/python3 " + ShellQuote(std::string(DEXMPC_SOURCE_DIR) + "/tools/report/sweep_plots.py") +
                              " " + ShellQuote(out);
  if (std::system(command.c_str()) != 0) throw std::runtime_error("the sweep's plots failed for " + out);
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  struct Options {
    std::string spec;
    std::string out;
    std::string gather;
    int jobs = 0;
    std::string sshlogin;
    bool prepare_only = false;
    bool no_plots = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("sweep", "Run an experiment many times with drawn parameters (docs/sweep.md)");
  cmd->add_option("spec", o->spec, "sweep spec (TOML)");
  cmd->add_option("--out", o->out, "sweep directory (default out/sweep-SPECNAME)");
  cmd->add_option("--jobs", o->jobs, "runs at once (default: one per core)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--sshlogin", o->sshlogin,
                  "GNU parallel's --sshlogin (e.g. 8/node1,8/node2): run the jobs there; needs the same paths on every node");
  cmd->add_flag("--prepare-only", o->prepare_only, "write the job list (jobs.txt) and stop, for another engine (scripts/sweep_slurm.sh)");
  cmd->add_option("--gather", o->gather, "only gather the table and plots of an existing sweep directory");
  cmd->add_flag("--no-plots", o->no_plots, "skip the plots");
  cmd->callback([o] {
    if (!o->gather.empty()) {
      Gather(o->gather, !o->no_plots);
      return;
    }
    if (o->spec.empty()) throw CLI::RequiredError("spec (or --gather DIR)");
    const SweepSpec spec = ReadSweepSpec(o->spec);
    try {
      MakeScenario(spec.experiment);  // a built-in name or an experiment file that loads
    } catch (const InputError& e) {
      throw InputError(o->spec, "experiment", e.what());
    }
    const std::string out = o->out.empty() ? "out/sweep-" + std::filesystem::path(o->spec).stem().string() : o->out;
    WriteSweepJobs(spec, ThisProgram(), std::filesystem::absolute(out).string());
    std::printf("sweep: %d runs of %s in %s\n", spec.runs, spec.experiment.c_str(), out.c_str());
    if (o->prepare_only) return;
    std::string command = "parallel --will-cite --halt never --joblog " + ShellQuote(out + "/joblog.tsv");
    command += o->jobs > 0 ? " --jobs " + std::to_string(o->jobs) : " --jobs 100%";
    if (!o->sshlogin.empty()) command += " --sshlogin " + ShellQuote(o->sshlogin);
    // on a terminal, GNU parallel's own progress bar: runs done, the estimated time left
    if (isatty(fileno(stderr))) command += " --bar";
    command += " < " + ShellQuote(out + "/jobs.txt");
    if (std::system(command.c_str()) != 0) std::fprintf(stderr, "sweep: GNU parallel reported failed jobs (see %s/joblog.tsv)\n", out.c_str());
    Gather(out, !o->no_plots);
  });
}

}  // namespace dexmpc
