// The launcher forwards the run options to its processes through the table: what each process is
// given reads back to the options launch was given (the world's and the controller's to every
// process, the planner's to the control process alone).
#include <gtest/gtest.h>

#include "dexmpc/processes/launcher.h"
#include "../common/run_options_values.h"

namespace dexmpc {
namespace {

TEST(LauncherArguments, EveryProcessReadsBackTheForwardedOptions) {
  LaunchSettings s;
  s.run = EveryRunOptionOffItsDefault();
  const RunOptions defaults;
  for (const bool control : {true, false}) {
    RunOptions read;
    ReadRunOptionArguments(ForwardedRunArguments(s, control), &read);
    const unsigned forwarded = kWorldOptions | kControllerOptions | (control ? kPlannerOptions : 0u);
    for (const RunOption& r : RunOptionTable()) {
      const RunOptions& expected = (r.group & forwarded) ? s.run : defaults;
      EXPECT_EQ(RunOptionText(r, read), RunOptionText(r, expected)) << r.name << (control ? " (control)" : "");
    }
  }
}

}  // namespace
}  // namespace dexmpc
