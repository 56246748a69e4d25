// A sweep's job list: one shell command per run, for any engine that runs lines of a file (GNU
// parallel locally or over ssh, a Slurm array job: scripts/sweep_slurm.sh).
//
// Layout of a sweep directory OUT:
//   OUT/spec.toml              a copy of the spec
//   OUT/draws.csv              run, seed, then one column per parameter (the spec's units)
//   OUT/jobs.txt               line i+1: the command of run i
//   OUT/runs/NNNN/             run i's log directory (summary.json, run.csv, ...), plus
//   OUT/runs/NNNN/output.txt   its stdout and stderr, and
//   OUT/runs/NNNN/exit_code    its exit status (124: killed by the timeout)
#pragma once

#include <string>
#include <vector>

#include "dexmpc/sweep/sweep_spec.h"

namespace dexmpc {

// Run i's directory name, "runs/0007".
std::string RunDirectory(int run);

// The command of run `run`: `timeout` around `dexmpc experiment` with the run's seed, draws and
// the spec's args, writing into OUT/runs/NNNN. `program` is the dexmpc executable.
std::string RunCommand(const SweepSpec& spec, int run, const std::string& program, const std::string& out_dir);

// Writes spec.toml, draws.csv and jobs.txt into out_dir (created). Throws std::runtime_error
// when a file cannot be written; previous run directories are left in place.
void WriteSweepJobs(const SweepSpec& spec, const std::string& program, const std::string& out_dir);

// Quotes a string for a POSIX shell.
std::string ShellQuote(const std::string& s);

}  // namespace dexmpc
