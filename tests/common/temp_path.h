// A path in the temporary directory that is the running test's own. ctest runs every test of a
// file as a process of its own, two at a time, so a fixed name would be shared, and raced, by the
// file's tests (one writing a model while another reads it).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace dexmpc::testing {

// <temp>/dexmpc_<stem>_<suite>.<test>_<pid><extension>
inline std::filesystem::path TestTempPath(const std::string& stem, const std::string& extension = "") {
  std::string name = "dexmpc_" + stem;
  if (const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info()) {
    name += std::string("_") + test->test_suite_name() + "." + test->name();
  }
  name += "_" + std::to_string(getpid()) + extension;
  std::replace(name.begin(), name.end(), '/', '_');  // parameterized tests' names
  return std::filesystem::temp_directory_path() / name;
}

}  // namespace dexmpc::testing
