// dexmpc report LOGDIR: the plots and index page of a run, by tools/report/report.py.
#include <cstdlib>
#include <memory>
#include <string>

#include "apps/dexmpc/commands.h"
#include "apps/dexmpc/report_runner.h"
#include "dexmpc/core/data_directory.h"
#include "dexmpc/sweep/sweep_jobs.h"  // ShellQuote

namespace dexmpc {

int RunReport(const std::string& log_dir) {
  // matplotlib comes from Debian's python3-matplotlib, installed for /usr/bin/python3
  const std::string command = "/usr/bin/python3 " + ShellQuote(DataPath("tools/report/report.py")) +
                              " " + ShellQuote(log_dir);
  return std::system(command.c_str());
}

void AddReportCommand(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("report", "Write plots and report.html for a run's log directory");
  cmd->add_option("logdir", *dir, "log directory")->required();
  cmd->callback([dir] {
    if (RunReport(*dir) != 0) throw std::runtime_error("the report failed for " + *dir);
  });
}

}  // namespace dexmpc
