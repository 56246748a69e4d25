#include "dexmpc/sweep/sweep_jobs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace dexmpc {
namespace {

std::ofstream OpenOut(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  return out;
}

}  // namespace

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

std::string RunCommand(const SweepSpec& spec, int run, const std::string& program, const std::string& out_dir) {
  const std::string dir = ShellQuote(out_dir + "/" + RunDirectory(run));
  char timeout[32];
  std::snprintf(timeout, sizeof timeout, "%.0f", std::ceil(spec.timeout_s));
  std::string command = "mkdir -p " + dir + " && timeout -k 10 " + timeout + " " + ShellQuote(program) +
                        " experiment " + ShellQuote(spec.experiment) + " --no-report --log " + dir +
                        " --seed " + std::to_string(spec.seed + run);
  const std::vector<double> values = DrawRun(spec, run);
  for (size_t i = 0; i < values.size(); ++i) {
    for (const std::string& a : ParameterArguments(spec.parameters[i].name, values[i])) command += " " + ShellQuote(a);
  }
  for (const std::string& a : spec.args) command += " " + ShellQuote(a);
  // the status is written whatever happened, so the table can tell a crash from a lost run
  command += " > " + dir + "/output.txt 2>&1; echo $? > " + dir + "/exit_code";
  return command;
}

void WriteSweepJobs(const SweepSpec& spec, const std::string& program, const std::string& out_dir) {
  namespace fs = std::filesystem;
  fs::create_directories(fs::path(out_dir) / "runs");
  if (fs::absolute(spec.path) != fs::absolute(fs::path(out_dir) / "spec.toml")) {
    fs::copy_file(spec.path, fs::path(out_dir) / "spec.toml", fs::copy_options::overwrite_existing);
  }
  std::ofstream draws = OpenOut(fs::path(out_dir) / "draws.csv");
  draws << "run,seed";
  for (const SweepParameter& p : spec.parameters) draws << "," << p.name;
  draws << "\n";
  std::ofstream jobs = OpenOut(fs::path(out_dir) / "jobs.txt");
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
  if (!draws || !jobs) throw std::runtime_error(out_dir + ": could not write the job list");
}

}  // namespace dexmpc
