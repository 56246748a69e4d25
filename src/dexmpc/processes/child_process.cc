#include "dexmpc/processes/child_process.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>

#include "dexmpc/processes/process_clock.h"

namespace dexmpc {

ChildProcess::ChildProcess(std::string name, const std::vector<std::string>& argv, const std::string& log_path)
    : name_(std::move(name)), log_path_(log_path) {
  if (argv.empty()) throw std::runtime_error(name_ + ": no program to start");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // the child reports a failed start through a pipe that its exec closes
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) throw std::runtime_error(name_ + ": cannot start " + argv[0] + ": " + std::strerror(errno));
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) {
    const int error = errno;
    close(report[0]);
    close(report[1]);
    throw std::runtime_error(name_ + ": cannot start " + argv[0] + ": " + std::strerror(error));
  }
  if (pid_ == 0) {
    // the child, until exec: async-signal-safe calls only
    int error = 0;
    if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(127);  // the parent already died
    if (!log_path_.empty()) {
      const int fd = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0 || dup2(fd, STDERR_FILENO) < 0) error = errno;
    }
    if (error == 0) {
      execvp(args[0], args.data());
      error = errno;
    }
    [[maybe_unused]] const ssize_t n = write(report[1], &error, sizeof error);
    _exit(127);
  }
  close(report[1]);
  int error = 0;
  ssize_t n;
  while ((n = read(report[0], &error, sizeof error)) < 0 && errno == EINTR) {
  }
  close(report[0]);
  if (n > 0) {
    int wstatus = 0;
    waitpid(pid_, &wstatus, 0);
    pid_ = -1;
    throw std::runtime_error(name_ + ": cannot start " + argv[0] + ": " + std::strerror(error));
  }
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
