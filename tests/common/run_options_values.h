// Run options with every row of the table off its default, for the round trips of the tests.
#pragma once

#include <cmath>

#include "dexmpc/experiments/run_options.h"

namespace dexmpc {

// Every row set to a value other than its default: a number inside its range with all 17 digits
// significant, an integer, a flag off, a file name, a choice other than the default's.
inline RunOptions EveryRunOptionOffItsDefault() {
  RunOptions o;
  const RunOptions defaults;
  for (const RunOption& r : RunOptionTable()) {
    switch (r.kind) {
      case RunOptionKind::kNumber:
        SetRunOption(r, r.min + (r.max - r.min) / std::sqrt(3.0), &o);
        break;
      case RunOptionKind::kInteger:
        SetRunOption(r, std::floor(r.min + (r.max - r.min) / 7), &o);
        break;
      case RunOptionKind::kFlag:
        SetRunOption(r, false, &o);
        break;
      case RunOptionKind::kText:
        SetRunOption(r, std::string("/some dir/") + r.name + ".file", &o);
        break;
      case RunOptionKind::kChoice:
        SetRunOption(r, RunOptionText(r, defaults) == r.choices.back() ? r.choices.front() : r.choices.back(), &o);
        break;
    }
  }
  return o;
}

}  // namespace dexmpc
