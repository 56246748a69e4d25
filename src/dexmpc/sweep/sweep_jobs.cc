#include "dexmpc/sweep/sweep_jobs.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "dexmpc/core/checked_file.h"
#include "dexmpc/core/error.h"

namespace dexmpc {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot read");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Checks that out_dir is this spec's (or new) and clears an earlier sweep's runs unless resuming.
void PrepareDirectory(const SweepSpec& spec, const fs::path& out, bool resume) {
  const std::string hash = SpecHash(spec.path);
  const fs::path hash_file = out / "spec_hash";
  std::error_code error;
  if (fs::exists(hash_file)) {
    std::string recorded = ReadAll(hash_file);
    while (!recorded.empty() && (recorded.back() == '\n' || recorded.back() == ' ')) recorded.pop_back();
    if (recorded != hash) {
      throw InputError(hash_file.string(), "",
                       "this directory holds the runs of another spec (hash " + recorded + "; " + spec.path + "'s is " +
                           hash + "): give another --out, or remove the directory");
    }
  } else if (fs::exists(out / "draws.csv") || (fs::exists(out / "runs") && !fs::is_empty(out / "runs", error))) {
    throw InputError(hash_file.string(), "",
                     "missing: the directory holds a sweep's runs without the hash of its spec: give another --out, "
                     "or remove the directory");
  }
  if (resume) {
    if (!fs::exists(out / "joblog.tsv")) {
      throw InputError((out / "joblog.tsv").string(), "", "missing: nothing to resume (run the sweep without --resume)");
    }
    return;
  }
  // a fresh sweep: nothing of an earlier one may be gathered as its own
  fs::remove_all(out / "runs", error);
  for (const char* stale : {"joblog.tsv", "sweep.csv", "sweep.md"}) fs::remove(out / stale, error);
}

}  // namespace

std::string SpecHash(const std::string& spec_path) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a
  for (unsigned char c : ReadAll(spec_path)) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

std::string ShellQuote(const std::string& s) {
  std::string quoted = "'";
  for (char c : s) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

std::string RunDirectory(int run) {
  char name[32];
  std::snprintf(name, sizeof name, "runs/%04d", run);
  return name;
}

std::vector<std::string> RunArguments(const SweepSpec& spec, int run, const std::string& program,
                                      const std::string& log_dir) {
  std::vector<std::string> argv = {program, "experiment", spec.experiment, "--no-report", "--log", log_dir,
                                   "--seed", std::to_string(spec.seed + run)};
  const std::vector<double> values = DrawRun(spec, run);
  for (size_t i = 0; i < values.size(); ++i) {
    for (const std::string& a : ParameterArguments(spec.parameters[i].name, values[i])) argv.push_back(a);
  }
  argv.insert(argv.end(), spec.args.begin(), spec.args.end());
  return argv;
}

std::string RunCommand(const SweepSpec& spec, int run, const std::string& program, const std::string& out_dir) {
  const std::string log_dir = out_dir + "/" + RunDirectory(run);
  const std::string dir = ShellQuote(log_dir);
  char timeout[32];
  std::snprintf(timeout, sizeof timeout, "%.0f", std::ceil(spec.timeout_s));
  std::string command = "mkdir -p " + dir + " && timeout -k 10 " + timeout;
  for (const std::string& a : RunArguments(spec, run, program, log_dir)) command += " " + ShellQuote(a);
  // the status is written whatever happened, so the table can tell a crash from a lost run
  command += " > " + dir + "/output.txt 2>&1; echo $? > " + dir + "/exit_code";
  return command;
}

void WriteSweepJobs(const SweepSpec& spec, const std::string& program, const std::string& out_dir, bool resume) {
  PrepareDirectory(spec, out_dir, resume);
  fs::create_directories(fs::path(out_dir) / "runs");
  if (fs::absolute(spec.path) != fs::absolute(fs::path(out_dir) / "spec.toml")) {
    WriteTextFile((fs::path(out_dir) / "spec.toml").string(), ReadAll(spec.path));
  }
  WriteTextFile((fs::path(out_dir) / "spec_hash").string(), SpecHash(spec.path) + "\n");
  std::ostringstream draws, jobs;
  draws << "run,seed";
  for (const SweepParameter& p : spec.parameters) draws << "," << p.name;
  draws << "\n";
  for (int run = 0; run < spec.runs; ++run) {
    draws << run << "," << spec.seed + run;
    char text[64];
    for (double v : DrawRun(spec, run)) {
      std::snprintf(text, sizeof text, "%.9g", v);
      draws << "," << text;
    }
    draws << "\n";
    jobs << RunCommand(spec, run, program, out_dir) << "\n";
  }
  WriteTextFile((fs::path(out_dir) / "draws.csv").string(), draws.str());
  WriteTextFile((fs::path(out_dir) / "jobs.txt").string(), jobs.str());
}

}  // namespace dexmpc
