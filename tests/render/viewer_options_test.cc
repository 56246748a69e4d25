// The viewer's command-line options.
#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/render/viewer_options.h"

namespace dexmpc {
namespace {

TEST(ViewerOptionsTest, TakesItsOptionsAndLeavesTheRest) {
  ViewerSettings settings;
  const std::vector<std::string> rest = ParseViewerOptions(
      {"run", "--frames", "10", "task.xml", "--screenshot", "/tmp/a.png", "--paused", "-v"},
      &settings);
  EXPECT_EQ(settings.max_frames, 10);
  EXPECT_EQ(settings.screenshot, "/tmp/a.png");
  EXPECT_TRUE(settings.start_paused);
  EXPECT_EQ(rest, (std::vector<std::string>{"run", "task.xml", "-v"}));
}

TEST(ViewerOptionsTest, RejectsBadValues) {
  ViewerSettings settings;
  EXPECT_THROW(ParseViewerOptions({"--frames"}, &settings), InputError);
  EXPECT_THROW(ParseViewerOptions({"--frames", "ten"}, &settings), InputError);
  EXPECT_THROW(ParseViewerOptions({"--frames", "-3"}, &settings), InputError);
  EXPECT_THROW(ParseViewerOptions({"--screenshot"}, &settings), InputError);
  EXPECT_EQ(settings.max_frames, 0);
}

}  // namespace
}  // namespace dexmpc
