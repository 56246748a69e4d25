#include "dexmpc/processes/child_process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>

#include "dexmpc/processes/process_clock.h"

extern char** environ;

namespace dexmpc {

ChildProcess::ChildProcess(std::string name, const std::vector<std::string>& argv, const std::string& log_path)
    : name_(std::move(name)), log_path_(log_path) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  const int error = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error(name_ + ": cannot start " + argv[0] + ": " + std::strerror(error));
}

ChildProcess::~ChildProcess() {
  if (Running()) {
    Signal(SIGKILL);
    Wait(1.0);
  }
}

bool ChildProcess::Running() {
  if (status_ >= 0 || pid_ <= 0) return false;
  int wstatus = 0;
  if (waitpid(pid_, &wstatus, WNOHANG) != pid_) return true;
  status_ = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
  return false;
}

void ChildProcess::Signal(int signal) {
  if (status_ < 0 && pid_ > 0) kill(pid_, signal);
}

bool ChildProcess::Wait(double timeout_s) {
  const double give_up = MonotonicNow() + timeout_s;
  while (Running()) {
    if (MonotonicNow() > give_up) return false;
    SleepUntil(MonotonicNow() + 0.005);
  }
  return true;
}

void ChildProcess::Stop(double timeout_s) {
  Signal(SIGTERM);
  if (!Wait(timeout_s)) {
    Signal(SIGKILL);
    Wait(1.0);
  }
}

std::string TailOf(const std::string& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const std::string& line : last) out += "  " + line + "\n";
  return out;
}

}  // namespace dexmpc
