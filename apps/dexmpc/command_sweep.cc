// dexmpc sweep SPEC --out DIR: an experiment run many times with drawn parameters (docs/sweep.md).
// The runs are separate processes, one job per core through GNU parallel; the table is gathered
// from their directories, so a run that crashes or times out is a failed row, never a lost one.
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "apps/dexmpc/commands.h"
#include "apps/dexmpc/interrupted.h"
#include "dexmpc/core/data_directory.h"
#include "dexmpc/core/error.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/processes/child_process.h"
#include "dexmpc/processes/process_clock.h"
#include "dexmpc/processes/stop_signal.h"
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
  const std::string command = "/usr/bin/python3 " + ShellQuote(DataPath("tools/report/sweep_plots.py")) +
                              " " + ShellQuote(out);
  if (std::system(command.c_str()) != 0) throw std::runtime_error("the sweep's plots failed for " + out);
}

// The first run's arguments, checked by `dexmpc experiment ... --check-only` (the options parsed,
// the task, the experiment and the plant made, nothing run) before any job starts: a spec whose
// args no run accepts fails here, naming them, instead of in every run.
void DryRunFirstJob(const SweepSpec& spec, const std::string& program, const std::string& out) {
  std::vector<std::string> argv = RunArguments(spec, 0, program, out + "/dry_run");
  argv.push_back("--check-only");
  const std::string log = out + "/dry_run.txt";
  std::filesystem::remove(log);
  ChildProcess dry("dry run", argv, log);
  if (!dry.Wait(600)) dry.Stop(1);
  if (dry.status() != 0) {
    std::string args;
    for (const std::string& a : spec.args) args += (args.empty() ? "" : " ") + a;
    throw InputError(spec.path, "args", "the first run does not start with them (" + args + "):\n" + TailOf(log, 4));
  }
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
    bool resume = false;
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
  cmd->add_flag("--resume", o->resume,
                "run only the runs of an interrupted sweep of the same spec in --out that have no exit status yet");
  cmd->callback([o] {
    if (!o->gather.empty()) {
      Gather(o->gather, !o->no_plots);
      return;
    }
    if (o->spec.empty()) throw CLI::RequiredError("spec (or --gather DIR)");
    StopSignal stop;  // from here Ctrl-C and SIGTERM stop the jobs, then the sweep exits non-zero
    const SweepSpec spec = ReadSweepSpec(o->spec);
    try {
      MakeScenario(spec.experiment);  // a built-in name or an experiment file that loads
    } catch (const InputError& e) {
      throw InputError(o->spec, "experiment", e.what());
    }
    const std::string out = o->out.empty() ? "out/sweep-" + std::filesystem::path(o->spec).stem().string() : o->out;
    const std::string absolute = std::filesystem::absolute(out).string();
    WriteSweepJobs(spec, ThisProgram(), absolute, o->resume);
    DryRunFirstJob(spec, ThisProgram(), absolute);
    std::printf("sweep: %d runs of %s in %s%s\n", spec.runs, spec.experiment.c_str(), out.c_str(),
                o->resume ? " (resumed: the runs that ended are kept)" : "");
    std::fflush(stdout);
    if (o->prepare_only) return;
    // GNU parallel's --resume skips the jobs its joblog has: the runs that ended
    std::vector<std::string> argv = {"parallel", "--will-cite", "--halt", "never", "--joblog", out + "/joblog.tsv",
                                     "--jobs", o->jobs > 0 ? std::to_string(o->jobs) : "100%", "--arg-file", out + "/jobs.txt"};
    if (o->resume) argv.push_back("--resume");
    if (!o->sshlogin.empty()) argv.insert(argv.end(), {"--sshlogin", o->sshlogin});
    // on a terminal, GNU parallel's own progress bar: runs done, the estimated time left
    if (isatty(fileno(stderr))) argv.push_back("--bar");
    ChildProcess parallel("GNU parallel", argv, "");
    bool stopped = false;
    while (parallel.Running()) {
      if (!stopped && stop.requested()) {
        // as Ctrl-C does: parallel ends its running jobs (their runs write no exit status) and starts none
        parallel.Signal(SIGINT);
        stopped = true;
      }
      SleepUntil(MonotonicNow() + 0.05);
    }
    // Ctrl-C signals the whole group: parallel may have ended on it before the loop saw it
    stopped = stopped || stop.requested();
    if (!stopped && parallel.status() != 0) {
      std::fprintf(stderr, "sweep: GNU parallel reported failed jobs (see %s/joblog.tsv)\n", out.c_str());
    }
    Gather(out, !o->no_plots && !stopped);
    if (stopped) {
      throw Interrupted(stop.signal_number(), "sweep: interrupted; its jobs are stopped. `dexmpc sweep " + o->spec +
                                                  " --out " + out + " --resume` runs the rest");
    }
  });
}

}  // namespace dexmpc
