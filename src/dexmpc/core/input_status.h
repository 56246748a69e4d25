/// \file
/// What became of one sensor input given to an estimator or a filter.
#pragma once

#include <string_view>

namespace dexmpc {

enum class InputStatus {
  kAccepted,    ///< the input was used
  kNonFinite,   ///< a time or value is NaN or infinite: dropped whole
  kOutOfOrder,  ///< older than an input already used: dropped
  kDuplicate,   ///< the same time as the previous input (e.g. a sample read twice): ignored
};

/// A short lowercase name for the status, such as "non-finite".
inline std::string_view InputStatusName(InputStatus status) {
  switch (status) {
    case InputStatus::kAccepted:
      return "accepted";
    case InputStatus::kNonFinite:
      return "non-finite";
    case InputStatus::kOutOfOrder:
      return "out of order";
    case InputStatus::kDuplicate:
      return "duplicate";
  }
  return "unknown";
}

}  // namespace dexmpc
