/// \file
/// A sweep's job list: one shell command per run, for any engine that runs lines of a file (GNU
/// parallel locally or over ssh, a Slurm array job: scripts/sweep_slurm.sh).
///
/// Layout of a sweep directory OUT:
/// ```
///   OUT/spec.toml              a copy of the spec
///   OUT/spec_hash              the spec's hash (SpecHash): the runs in OUT are that spec's
///   OUT/draws.csv              run, seed, then one column per parameter (the spec's units)
///   OUT/jobs.txt               line i+1: the command of run i
///   OUT/runs/NNNN/             run i's log directory (summary.json, run.csv, ...), plus
///   OUT/runs/NNNN/output.txt   its stdout and stderr, and
///   OUT/runs/NNNN/exit_code    its exit status (124: killed by the timeout)
///   OUT/joblog.tsv             GNU parallel's joblog: the runs that ended (--resume skips them)
/// ```
#pragma once

#include <string>
#include <vector>

#include "dexmpc/sweep/sweep_spec.h"

namespace dexmpc {

/// Run i's directory name, "runs/0007".
std::string RunDirectory(int run);

/// The arguments of run `run`'s `dexmpc experiment` (program first): the run's seed, draws and the
/// spec's args, its log in log_dir.
std::vector<std::string> RunArguments(const SweepSpec& spec, int run, const std::string& program,
                                      const std::string& log_dir);

/// The command of run `run`: `timeout` around RunArguments, writing into OUT/runs/NNNN. `program`
/// is the dexmpc executable.
std::string RunCommand(const SweepSpec& spec, int run, const std::string& program, const std::string& out_dir);

/// The hash of a spec file's bytes (FNV-1a, 64 bits, as 16 hex digits). Throws InputError when the
/// file cannot be read.
std::string SpecHash(const std::string& spec_path);

/// Writes spec.toml, spec_hash, draws.csv and jobs.txt into out_dir (created). A directory that
/// records another spec's hash, or holds runs and records none, is refused (InputError naming
/// OUT/spec_hash): another spec's runs are never gathered as this one's. Without `resume` the
/// runs of an earlier sweep of the same spec are removed with its joblog and tables (it starts
/// afresh); with it they stay, and resuming a directory without a joblog is an InputError. Every
/// write is checked (InputError naming the file).
void WriteSweepJobs(const SweepSpec& spec, const std::string& program, const std::string& out_dir,
                    bool resume = false);

/// Quotes a string for a POSIX shell.
std::string ShellQuote(const std::string& s);

}  // namespace dexmpc
