/// \file
/// The clock and the session of a process: the host's monotonic clock in seconds (shared by the
/// processes of one host), sleeping until a time on it, and a session number drawn at start-up
/// (a restarted process is then told apart from the one before: receive_filter.h).
#pragma once

#include <cstdint>

namespace dexmpc {

double MonotonicNow();
void SleepUntil(double time);
uint16_t NewSession();

}  // namespace dexmpc
