/// \file
/// A finished (or partly finished) sweep gathered into one table: a row per run, whatever became
/// of it, with its draws, its status and its figures from summary.json.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace dexmpc {

/// What became of a run. Only kPassed counts as a success; every other status is a failed run.
enum class RunStatus {
  kPassed,    ///< ran to the end and met the experiment's targets
  kFailed,    ///< ran to the end and missed them
  kCrashed,   ///< exited with an error or a signal, or left no readable summary.json
  kTimedOut,  ///< killed by the sweep's timeout (exit status 124 or 137)
  kNotRun,    ///< no exit status yet (the job has not run, or is still running)
};
const char* RunStatusName(RunStatus status);

struct SweepRow {
  int run = 0;
  std::uint64_t seed = 0;
  std::vector<double> draws;  ///< one per SweepTable::parameters
  RunStatus status = RunStatus::kNotRun;
  int exit_code = -1;
  std::string problem;  ///< for kCrashed: what was wrong (exit status, the summary's error)
  std::map<std::string, double> figures;  ///< summary.json's numbers (booleans as 0/1; null as NaN)
};

struct SweepTable {
  std::string experiment;
  std::vector<std::string> parameters;
  std::vector<SweepRow> rows;  ///< by run
  std::vector<std::string> figures;  ///< every figure name seen, sorted

  int Count(RunStatus status) const;
  double success_rate() const { return rows.empty() ? 0 : double(Count(RunStatus::kPassed)) / rows.size(); }
};

/// Reads OUT/draws.csv and each run's exit_code and summary.json (sweep_jobs.h). Throws
/// InputError naming the file for a missing or malformed draws.csv; a run's bad files make that
/// run kCrashed, never an exception.
SweepTable GatherSweep(const std::string& out_dir);

/// OUT/sweep.csv: run, seed, status, passed, then the parameters, then the figures (NaN empty).
void WriteSweepCsv(const SweepTable& table, const std::string& path);
/// OUT/sweep.md: the counts and success rate, error_rms_mm's spread, success and error against
/// each parameter (four bins over its drawn range), and the runs that did not pass.
void WriteSweepMarkdown(const SweepTable& table, const std::string& path);

}  // namespace dexmpc
