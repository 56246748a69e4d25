#include "apps/dexmpc/plant_options.h"

#include <string>

namespace dexmpc {
namespace {

const char* TypeName(const RunOption& r) {
  switch (r.kind) {
    case RunOptionKind::kNumber:
      return "FLOAT";
    case RunOptionKind::kInteger:
      return "INT";
    case RunOptionKind::kChoice:
      return "NAME";
    case RunOptionKind::kFlag:
    case RunOptionKind::kText:
      break;
  }
  return "TEXT";
}

void AddRow(CLI::App* cmd, const RunOption& row, RunOptions* o) {
  const RunOption* r = &row;  // the table lives as long as the program
  if (r->kind == RunOptionKind::kFlag) {
    cmd->add_flag_callback(CommandLineFlag(*r), [r, o] { SetRunOption(*r, false, o); }, RunOptionHelp(*r, *o));
    return;
  }
  cmd->add_option_function<std::string>(
         CommandLineFlag(*r),
         [r, o](const std::string& text) {
           try {
             SetRunOptionText(*r, text, o);
           } catch (const RunOptionError& e) {
             throw CLI::ValidationError(e.what());
           }
         },
         RunOptionHelp(*r, *o))
      ->type_name(TypeName(*r));
}

}  // namespace

void AddRunOptions(CLI::App* cmd, unsigned groups, RunOptions* o) {
  for (const RunOption& r : RunOptionTable()) {
    if (r.group & groups) AddRow(cmd, r, o);
  }
}

void AddRunOptions(CLI::App* cmd, std::initializer_list<const char*> names, RunOptions* o) {
  for (const char* name : names) {
    const RunOption* r = FindRunOption(name);
    if (!r) throw std::logic_error(std::string("no run option ") + name);
    AddRow(cmd, *r, o);
  }
}

}  // namespace dexmpc
