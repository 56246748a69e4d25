/// \file
/// A process `launch` (or `sweep`) started: spawned with its output going to a log file, polled,
/// signalled and waited for with a bound (nothing here blocks without one). It ends when the
/// thread that started it does, however that dies (the kernel sends it SIGTERM: PR_SET_PDEATHSIG),
/// so a killed launcher leaves no child holding its ports: start children from the thread that
/// lives as long as they should (the main thread).
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace dexmpc {

class ChildProcess {
 public:
  /// Starts argv[0] (a path, or a name looked up in PATH) with argv, stdout and stderr appended to
  /// log_path ("": the parent's). Throws std::runtime_error naming the program when it cannot be
  /// started.
  ChildProcess(std::string name, const std::vector<std::string>& argv, const std::string& log_path);
  ~ChildProcess();  ///< kills it if it still runs
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  const std::string& log_path() const { return log_path_; }
  pid_t pid() const { return pid_; }

  /// Whether it still runs (reaps it when it has ended).
  bool Running();
  void Signal(int signal);
  /// Waits up to timeout_s for it to end; true when it has.
  bool Wait(double timeout_s);
  /// Asks it to stop (SIGTERM), waits up to timeout_s, then kills it (SIGKILL).
  void Stop(double timeout_s);
  /// Its exit status: the code it exited with, 128 + the signal that ended it, -1 while running.
  int status() const { return status_; }

 private:
  std::string name_, log_path_;
  pid_t pid_ = -1;
  int status_ = -1;
};

/// The last `lines` lines of a text file ("" when it cannot be read), for error messages.
std::string TailOf(const std::string& path, int lines);

}  // namespace dexmpc
