// The launcher's children: exit statuses, a bounded wait, a stop that ends even a process that
// ignores SIGTERM.
#include <csignal>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dexmpc/processes/child_process.h"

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

}  // namespace
}  // namespace dexmpc
