// The launcher's children: exit statuses, a bounded wait, a stop that ends even a process that
// ignores SIGTERM.
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/processes/child_process.h"
#include "dexmpc/processes/process_clock.h"

namespace dexmpc {
namespace {

std::string LogPath(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string("dexmpc_child_") + name + ".log")).string();
}

TEST(ChildProcess, ItsExitStatusAndItsOutput) {
  std::filesystem::remove(LogPath("exit"));
  ChildProcess p("shell", {"/bin/sh", "-c", "echo hello; echo oops >&2; exit 3"}, LogPath("exit"));
  ASSERT_TRUE(p.Wait(10));
  EXPECT_EQ(p.status(), 3);
  EXPECT_FALSE(p.Running());
  EXPECT_EQ(TailOf(LogPath("exit"), 1), "  oops\n");
  EXPECT_EQ(TailOf(LogPath("exit"), 5), "  hello\n  oops\n");
}

TEST(ChildProcess, StopEndsEvenOneThatIgnoresSigterm) {
  ChildProcess p("stubborn", {"/bin/sh", "-c", "trap '' TERM; sleep 30"}, LogPath("stop"));
  EXPECT_FALSE(p.Wait(0.05));
  EXPECT_TRUE(p.Running());
  p.Stop(0.2);
  EXPECT_FALSE(p.Running());
  EXPECT_EQ(p.status(), 128 + SIGKILL);
}

TEST(ChildProcess, AProgramThatDoesNotExistIsAnError) {
  EXPECT_THROW(ChildProcess("ghost", {"/nonexistent/dexmpc"}, LogPath("ghost")), std::runtime_error);
}

// A launcher that dies (SIGKILL: no destructor runs) takes its children with it: the kernel sends
// them SIGTERM (PR_SET_PDEATHSIG), so none is left holding its port.
TEST(ChildProcess, EndsWhenTheProcessThatStartedItDies) {
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);  // the orphan comes to this test, to be reaped
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const pid_t launcher = fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    ChildProcess child("sleeper", {"/bin/sleep", "30"}, LogPath("orphan"));
    const pid_t pid = child.pid();
    if (write(pipe_fds[1], &pid, sizeof pid) != sizeof pid) _exit(2);
    pause();  // until killed
    _exit(0);
  }
  pid_t sleeper = -1;
  ASSERT_EQ(read(pipe_fds[0], &sleeper, sizeof sleeper), static_cast<ssize_t>(sizeof sleeper));
  close(pipe_fds[0]);
  close(pipe_fds[1]);
  kill(launcher, SIGKILL);
  ASSERT_EQ(waitpid(launcher, nullptr, 0), launcher);
  int status = 0;
  pid_t reaped = 0;
  for (const double give_up = MonotonicNow() + 10; reaped == 0 && MonotonicNow() < give_up;) {
    reaped = waitpid(sleeper, &status, WNOHANG);
    if (reaped == 0) SleepUntil(MonotonicNow() + 0.01);
  }
  ASSERT_EQ(reaped, sleeper) << "the child outlived its launcher";
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
}

TEST(ChildProcess, WithoutALogItWritesWhereItsParentDoes) {
  const std::string out = LogPath("inherit");
  std::filesystem::remove(out);
  const pid_t parent = fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {  // a parent whose stdout is a file
    if (!freopen(out.c_str(), "w", stdout)) _exit(2);
    ChildProcess echo("echo", {"/bin/echo", "inherited"}, "");
    _exit(echo.Wait(10) && echo.status() == 0 ? 0 : 3);
  }
  int status = 0;
  ASSERT_EQ(waitpid(parent, &status, 0), parent);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(TailOf(out, 1), "  inherited\n");
}

}  // namespace
}  // namespace dexmpc
