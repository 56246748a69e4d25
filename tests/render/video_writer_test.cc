// Videos through ffmpeg, from synthetic frames (no display needed; needs ffmpeg and ffprobe).
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/render/render_error.h"
#include "dexmpc/render/video_writer.h"
#include "render_test_util.h"

namespace dexmpc {
namespace {

// A moving gradient, so the encoder has something to encode.
std::vector<unsigned char> Frame(int width, int height, int index) {
  std::vector<unsigned char> rgb(3 * width * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      unsigned char* p = &rgb[3 * (y * width + x)];
      p[0] = static_cast<unsigned char>(x + 4 * index);
      p[1] = static_cast<unsigned char>(y);
      p[2] = static_cast<unsigned char>(128 + index);
    }
  }
  return rgb;
}

TEST(VideoWriterTest, WritesTwoSecondsAt30FpsAs60Frames) {
  const std::string path = render_test::TempPath("two_seconds.mp4");
  VideoSettings settings;
  settings.width = 320;
  settings.height = 240;
  settings.fps = 30;
  {
    VideoWriter writer(path, settings);
    for (int i = 0; i < 60; ++i) writer.Write(Frame(320, 240, i));
    writer.Close();
    EXPECT_EQ(writer.frames(), 60);
    writer.Close();  // idempotent
  }
  const render_test::VideoInfo info = render_test::Probe(path);
  EXPECT_EQ(info.frames, 60);
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);
  const std::string duration =
      render_test::Run("ffprobe -v error -show_entries format=duration -of csv=p=0 '" + path + "'");
  EXPECT_NEAR(std::stod(duration), 2.0, 0.05);
  std::filesystem::remove(path);
}

TEST(VideoWriterTest, ClosesInItsDestructor) {
  const std::string path = render_test::TempPath("destructor.mp4");
  VideoSettings settings;
  settings.width = 64;
  settings.height = 48;
  {
    VideoWriter writer(path, settings);
    for (int i = 0; i < 5; ++i) writer.Write(Frame(64, 48, i).data());
  }
  EXPECT_EQ(render_test::Probe(path).frames, 5);
  std::filesystem::remove(path);
}

TEST(VideoWriterTest, ReportsAMissingFfmpeg) {
  VideoSettings settings;
  settings.ffmpeg = "ffmpeg-that-is-not-installed";
  try {
    VideoWriter writer(render_test::TempPath("missing.mp4"), settings);
    FAIL() << "started a missing ffmpeg";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("not installed"), std::string::npos) << e.what();
  }
  std::filesystem::remove(render_test::TempPath("missing.mp4"));
}

TEST(VideoWriterTest, ReportsAFailingFfmpegOnClose) {
  const std::string path = render_test::TempPath("failing.mp4");
  VideoSettings settings;
  settings.width = 64;
  settings.height = 48;
  settings.preset = "no-such-preset";  // libx264 refuses it: ffmpeg exits with an error
  try {
    VideoWriter writer(path, settings);
    for (int i = 0; i < 30; ++i) writer.Write(Frame(64, 48, i));
    writer.Close();
    FAIL() << "ffmpeg's failure was not reported";
  } catch (const RenderError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ffmpeg"), std::string::npos) << what;
    EXPECT_NE(what.find("exit status"), std::string::npos) << what;
  }
  std::filesystem::remove(path);
}

TEST(VideoWriterTest, RejectsBadSettingsFramesAndPaths) {
  VideoSettings odd;
  odd.width = 321;
  EXPECT_THROW(VideoWriter(render_test::TempPath("odd.mp4"), odd), RenderError);
  VideoSettings no_fps;
  no_fps.fps = 0;
  EXPECT_THROW(VideoWriter(render_test::TempPath("fps.mp4"), no_fps), RenderError);
  EXPECT_THROW(VideoWriter("/no/such/folder/video.mp4"), RenderError);

  const std::string path = render_test::TempPath("sizes.mp4");
  VideoSettings settings;
  settings.width = 64;
  settings.height = 48;
  VideoWriter writer(path, settings);
  EXPECT_THROW(writer.Write(std::vector<unsigned char>(10)), RenderError);
  writer.Write(Frame(64, 48, 0));
  writer.Close();
  EXPECT_THROW(writer.Write(Frame(64, 48, 1)), RenderError);  // after Close
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dexmpc
