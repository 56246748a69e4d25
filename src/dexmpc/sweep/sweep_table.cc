#include "dexmpc/sweep/sweep_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dexmpc/core/checked_file.h"
#include "dexmpc/core/error.h"
#include "dexmpc/sweep/sweep_jobs.h"

namespace dexmpc {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

double ParseNumber(const std::string& text, const std::string& file, const std::string& where) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw InputError(file, where, "'" + text + "' is not a number");
  return v;
}

void ReadRun(const fs::path& dir, SweepRow* row) {
  std::ifstream code_file(dir / "exit_code");
  if (!code_file) {
    row->status = RunStatus::kNotRun;
    return;
  }
  if (!(code_file >> row->exit_code)) {
    row->status = RunStatus::kCrashed;
    row->problem = "unreadable exit_code";
    return;
  }
  if (row->exit_code == 124 || row->exit_code == 137) {
    row->status = RunStatus::kTimedOut;
    return;
  }
  if (row->exit_code != 0) {
    row->status = RunStatus::kCrashed;
    row->problem = "exit status " + std::to_string(row->exit_code);
    // the program's own message, when it left one
    std::ifstream output(dir / "output.txt");
    std::string line, last;
    while (std::getline(output, line)) {
      if (!line.empty()) last = line;
    }
    if (!last.empty()) row->problem += ": " + last.substr(0, 200);
    std::replace(row->problem.begin(), row->problem.end(), '|', '/');  // a markdown cell
    return;
  }
  std::ifstream summary(dir / "summary.json");
  nlohmann::json json;
  try {
    summary >> json;
  } catch (const std::exception& e) {
    row->status = RunStatus::kCrashed;
    row->problem = "no readable summary.json";
    return;
  }
  if (!json.is_object() || !json.contains("passed") || !json["passed"].is_boolean()) {
    row->status = RunStatus::kCrashed;
    row->problem = "summary.json has no \"passed\"";
    return;
  }
  for (const auto& [key, value] : json.items()) {
    if (value.is_number()) row->figures[key] = value.get<double>();
    if (value.is_boolean()) row->figures[key] = value.get<bool>() ? 1 : 0;
    if (value.is_null()) row->figures[key] = NAN;
  }
  row->status = json["passed"].get<bool>() ? RunStatus::kPassed : RunStatus::kFailed;
}

std::string Format(double v) {
  if (std::isnan(v)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

double ErrorOf(const SweepRow& row) {
  const auto it = row.figures.find("error_rms_mm");
  return it == row.figures.end() ? NAN : it->second;
}

}  // namespace

const char* RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kPassed: return "passed";
    case RunStatus::kFailed: return "failed";
    case RunStatus::kCrashed: return "crashed";
    case RunStatus::kTimedOut: return "timeout";
    case RunStatus::kNotRun: return "not run";
  }
  return "?";
}

int SweepTable::Count(RunStatus status) const {
  return static_cast<int>(std::count_if(rows.begin(), rows.end(), [&](const SweepRow& r) { return r.status == status; }));
}

SweepTable GatherSweep(const std::string& out_dir) {
  // the runs are the recorded spec's: a spec.toml that is not it (copied or edited since) is refused
  if (const fs::path hash = fs::path(out_dir) / "spec_hash"; fs::exists(hash)) {
    std::ifstream in(hash);
    std::string recorded;
    in >> recorded;
    if (recorded != SpecHash((fs::path(out_dir) / "spec.toml").string())) {
      throw InputError(hash.string(), "", "is not the hash of " + (fs::path(out_dir) / "spec.toml").string() +
                                              ": the runs are another spec's");
    }
  }
  const fs::path draws_path = fs::path(out_dir) / "draws.csv";
  const std::string file = draws_path.string();
  std::ifstream draws(draws_path);
  if (!draws) throw InputError(file, "", "cannot read (is this a sweep directory?)");
  std::string line;
  if (!std::getline(draws, line)) throw InputError(file, "line 1", "empty");
  const std::vector<std::string> header = SplitCsv(line);
  if (header.size() < 2 || header[0] != "run" || header[1] != "seed") {
    throw InputError(file, "line 1", "must start with run,seed");
  }
  SweepTable table;
  table.parameters.assign(header.begin() + 2, header.end());
  std::set<std::string> figures;
  for (int number = 2; std::getline(draws, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    const std::string where = "line " + std::to_string(number);
    if (cells.size() != header.size()) throw InputError(file, where, "has " + std::to_string(cells.size()) + " cells, the header " + std::to_string(header.size()));
    SweepRow row;
    row.run = static_cast<int>(ParseNumber(cells[0], file, where));
    row.seed = static_cast<std::uint64_t>(ParseNumber(cells[1], file, where));
    for (size_t i = 2; i < cells.size(); ++i) row.draws.push_back(ParseNumber(cells[i], file, where));
    ReadRun(fs::path(out_dir) / RunDirectory(row.run), &row);
    for (const auto& [key, value] : row.figures) figures.insert(key);
    table.rows.push_back(std::move(row));
  }
  figures.erase("passed");
  table.figures.assign(figures.begin(), figures.end());
  // the experiment's name for the page's title, from the first run that wrote a summary
  for (const SweepRow& row : table.rows) {
    std::ifstream summary(fs::path(out_dir) / RunDirectory(row.run) / "summary.json");
    nlohmann::json json = nlohmann::json::parse(summary, nullptr, false);
    if (json.is_object() && json.contains("experiment") && json["experiment"].is_string()) {
      table.experiment = json["experiment"].get<std::string>();
      break;
    }
  }
  return table;
}

void WriteSweepCsv(const SweepTable& table, const std::string& path) {
  std::ostringstream out;
  out << "run,seed,status,passed";
  for (const std::string& p : table.parameters) out << "," << p;
  for (const std::string& f : table.figures) out << "," << f;
  out << "\n";
  for (const SweepRow& row : table.rows) {
    out << row.run << "," << row.seed << "," << RunStatusName(row.status) << ","
        << (row.status == RunStatus::kPassed ? 1 : 0);
    for (double v : row.draws) out << "," << Format(v);
    for (const std::string& f : table.figures) {
      const auto it = row.figures.find(f);
      out << "," << (it == row.figures.end() ? "" : Format(it->second));
    }
    out << "\n";
  }
  WriteTextFile(path, out.str());
}

void WriteSweepMarkdown(const SweepTable& table, const std::string& path) {
  std::ostringstream out;
  const int n = static_cast<int>(table.rows.size());
  char text[256];
  out << "# Sweep: " << (table.experiment.empty() ? "?" : table.experiment) << ", " << n << " runs\n\n";
  out << "| runs | passed | failed | crashed | timed out | not run | success rate |\n|---|---|---|---|---|---|---|\n";
  std::snprintf(text, sizeof text, "| %d | %d | %d | %d | %d | %d | %.1f%% |\n\n", n, table.Count(RunStatus::kPassed),
                table.Count(RunStatus::kFailed), table.Count(RunStatus::kCrashed), table.Count(RunStatus::kTimedOut),
                table.Count(RunStatus::kNotRun), 100 * table.success_rate());
  out << text;
  std::vector<double> errors;
  for (const SweepRow& row : table.rows) {
    if (!std::isnan(ErrorOf(row))) errors.push_back(ErrorOf(row));
  }
  std::snprintf(text, sizeof text, "error_rms_mm over the %zu runs that finished: median %.3g, 90%% %.3g, max %.3g\n\n",
                errors.size(), Quantile(errors, 0.5), Quantile(errors, 0.9), Quantile(errors, 1.0));
  out << text;
  for (size_t p = 0; p < table.parameters.size(); ++p) {
    double lo = INFINITY, hi = -INFINITY;
    for (const SweepRow& row : table.rows) lo = std::min(lo, row.draws[p]), hi = std::max(hi, row.draws[p]);
    if (!(hi > lo)) continue;  // a fixed parameter
    out << "## " << table.parameters[p] << "\n\n| range | runs | success | median error_rms_mm |\n|---|---|---|---|\n";
    constexpr int kBins = 4;
    for (int b = 0; b < kBins; ++b) {
      const double a = lo + (hi - lo) * b / kBins, z = lo + (hi - lo) * (b + 1) / kBins;
      int runs = 0, passed = 0;
      std::vector<double> bin_errors;
      for (const SweepRow& row : table.rows) {
        const double v = row.draws[p];
        if (v < a || (v >= z && b < kBins - 1) || v > z) continue;
        ++runs;
        passed += row.status == RunStatus::kPassed;
        if (!std::isnan(ErrorOf(row))) bin_errors.push_back(ErrorOf(row));
      }
      std::snprintf(text, sizeof text, "| %.4g - %.4g | %d | %s | %.3g |\n", a, z, runs,
                    runs ? (std::to_string(passed) + "/" + std::to_string(runs)).c_str() : "-",
                    Quantile(bin_errors, 0.5));
      out << text;
    }
    out << "\n";
  }
  out << "## Runs that did not pass\n\n| run | seed | status | error_rms_mm |";
  for (const std::string& p : table.parameters) out << " " << p << " |";
  out << " problem |\n|---|---|---|---|";
  for (size_t p = 0; p < table.parameters.size(); ++p) out << "---|";
  out << "---|\n";
  for (const SweepRow& row : table.rows) {
    if (row.status == RunStatus::kPassed) continue;
    out << "| " << row.run << " | " << row.seed << " | " << RunStatusName(row.status) << " | " << Format(ErrorOf(row)) << " |";
    for (double v : row.draws) out << " " << Format(v) << " |";
    out << " " << row.problem << " |\n";
  }
  WriteTextFile(path, out.str());
}

}  // namespace dexmpc
