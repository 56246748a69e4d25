// A command stopped by SIGINT or SIGTERM (processes/stop_signal.h) after it has closed its files:
// main prints what() and exits with 128 + the signal's number, as a shell reports a signal.
#pragma once

#include <stdexcept>
#include <string>

namespace dexmpc {

class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  int signal() const { return signal_; }
  int exit_status() const { return 128 + signal_; }

 private:
  int signal_;
};

}  // namespace dexmpc
