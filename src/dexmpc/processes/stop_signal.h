// SIGINT and SIGTERM, through Asio's signal_set: a process's loop polls requested() and ends
// cleanly (writing its report) instead of dying mid-write.
#pragma once

#include <memory>

namespace dexmpc {

class StopSignal {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  // True once either signal has arrived (handles any that are waiting; never blocks).
  bool requested();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dexmpc
