// The text of the InputError a call throws, for the tests of bad input.
#pragma once

#include <functional>
#include <string>

#include "dexmpc/core/error.h"

namespace dexmpc::testing {

// "file: element: problem" of the InputError f throws, or "" when it throws none.
inline std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace dexmpc::testing
