// dexmpc: the command-line program. Each subcommand lives in a file of its own.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "apps/dexmpc/commands.h"
#include "apps/dexmpc/interrupted.h"
#include "dexmpc/core/data_directory.h"

int main(int argc, char** argv) {
  CLI::App app{"dexmpc: receding-horizon optimal control of dexterous manipulation"};
  // the version, and where the built-in experiments and default task are read from
  app.set_version_flag("--version", [] { return "dexmpc " DEXMPC_VERSION "\ndata: " + dexmpc::DataDirectory(); });
  app.require_subcommand(1);
  dexmpc::AddInfoCommand(app);
  dexmpc::AddPlanCommand(app);
  dexmpc::AddRunCommand(app);
  dexmpc::AddExperimentCommand(app);
  dexmpc::AddReportCommand(app);
  dexmpc::AddViewCommand(app);
  dexmpc::AddCalibrateCommand(app);
  dexmpc::AddSweepCommand(app);
  dexmpc::AddProcessCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const dexmpc::Interrupted& e) {
    std::fprintf(stderr, "dexmpc: %s\n", e.what());
    return e.exit_status();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dexmpc: %s\n", e.what());
    return 1;
  }
  return 0;
}
