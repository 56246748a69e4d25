/// \file
/// SIGINT and SIGTERM, through Asio's signal_set: a process's or a command's loop polls
/// requested() and ends cleanly (writing its report, its logs' last rows) instead of dying
/// mid-write. While one exists the two signals no longer end the process by themselves.
#pragma once

#include <memory>

namespace dexmpc {

class StopSignal {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  /// True once either signal has arrived (handles any that are waiting; never blocks).
  bool requested();
  /// The signal that arrived first (SIGINT or SIGTERM); 0 before one.
  int signal_number() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dexmpc
