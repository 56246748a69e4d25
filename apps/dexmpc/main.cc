// dexmpc: the command-line program. Each subcommand lives in a file of its own.
#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"dexmpc: receding-horizon optimal control of dexterous manipulation"};
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
