// A long command's progress line: what it says, that it rewrites itself in place and clears
// itself at the end on a terminal, and that it writes nothing elsewhere.
#include "dexmpc/core/progress_line.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace dexmpc {
namespace {

// What a stream received.
std::string Contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}

TEST(ProgressLine, SaysTheTimeTheRateAndTheTimeLeft) {
  // 4 of 12 simulated seconds in 2 wall seconds: 2x real time, 4 s left
  EXPECT_EQ(ProgressLine::Format("lift-drop", 4, 12, "s", 2.0), "lift-drop  4.00 / 12.00 s  2x real time  about 4 s left");
  // 25 of 100 runs in 50 s: half a run per second, 150 s left
  EXPECT_EQ(ProgressLine::Format("sweep", 25, 100, "runs", 50.0), "sweep  25.00 / 100.00 runs  0.5 runs per second  about 150 s left");
  EXPECT_EQ(ProgressLine::Format("run", 0, 8, "s", 0.0), "run  0.00 / 8.00 s");  // no rate yet
}

TEST(ProgressLine, RewritesOneLineOnATerminalAndClearsIt) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressLine line("x", 10, "s", f, /*enabled=*/true, /*period=*/0);
    line.Update(1);
    line.Update(2);
  }
  const std::string s = Contents(f);
  EXPECT_EQ(s.find('\n'), std::string::npos) << s;  // one line, rewritten
  EXPECT_NE(s.find("\rx  1.00 / 10.00 s"), std::string::npos) << s;
  EXPECT_NE(s.find("\rx  2.00 / 10.00 s"), std::string::npos) << s;
  EXPECT_EQ(s.back(), '\r');  // cleared at the end, the cursor at the line's start
  std::fclose(f);
}

TEST(ProgressLine, WritesNothingWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressLine line("x", 10, "s", f);  // a file: not a terminal
    line.Update(5);
    line.Finish();
  }
  EXPECT_EQ(Contents(f), "");
  std::fclose(f);
}

}  // namespace
}  // namespace dexmpc
