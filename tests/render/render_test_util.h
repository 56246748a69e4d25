// Helpers of the rendering tests: the display check, commands, images decoded by ffmpeg.
#pragma once

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/render/render_error.h"

namespace dexmpc::render_test {

inline const std::string kWorld = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/world.xml";
inline const std::string kTask = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
inline const char* const kXvfb = "xvfb-run -a -s \"-screen 0 1280x1024x24\"";

// Tests that open windows or GL contexts: they fail, never skip, without a display.
class DisplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* display = std::getenv("DISPLAY");
    ASSERT_TRUE(display && *display)
        << "this test needs a display (DISPLAY is not set): run it under " << kXvfb
        << " (ctest label 'display')";
  }
};

// The body of a death test's child: with DISPLAY unset, `open` (which opens a window or a GL
// context) must throw a RenderError that tells the user to run under xvfb-run. Exits 0 if so.
template <typename Open>
[[noreturn]] void ExitZeroIfItAsksForXvfb(const char* what, Open open) {
  unsetenv("DISPLAY");
  try {
    open();
    std::fprintf(stderr, "created a %s without a display\n", what);
  } catch (const RenderError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    std::_Exit(std::string(e.what()).find("xvfb-run") != std::string::npos ? 0 : 1);
  }
  std::_Exit(1);
}

// A fresh path in the test's temporary folder.
inline std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TEST_TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/dexmpc_render_" + name;
}

// Runs a shell command; returns its stdout and sets *status to its exit status.
inline std::string Run(const std::string& command, int* status = nullptr) {
  std::string out;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  const int s = pclose(pipe);
  if (status) *status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return out;
}

// The number of frames and the size of a video's first stream, by ffprobe.
struct VideoInfo {
  int frames = -1, width = -1, height = -1;
};
inline VideoInfo Probe(const std::string& path) {
  VideoInfo info;
  int status = -1;
  const std::string out =
      Run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=nb_read_frames,width,height -of csv=p=0 '" +
              path + "'",
          &status);
  // csv order follows the stream's field order: width,height,nb_read_frames
  if (status == 0) std::sscanf(out.c_str(), "%d,%d,%d", &info.width, &info.height, &info.frames);
  return info;
}

// An image decoded by ffmpeg (an independent check of the file): RGB, top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};
inline Image DecodeWithFfmpeg(const std::string& path) {
  const VideoInfo info = Probe(path);
  if (info.width <= 0 || info.height <= 0) return Image{};
  int status = -1;
  const std::string pixels =
      Run("ffmpeg -v error -i '" + path + "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -", &status);
  if (status != 0) return Image{};
  Image image;
  image.width = info.width;
  image.height = info.height;
  image.rgb.assign(pixels.begin(), pixels.end());
  return image;
}

// Pixels of the object's orange (rgba 0.85 0.5 0.2, lit and shaded): red well above green well
// above blue.
inline bool Orange(const unsigned char* p) {
  const int r = p[0], g = p[1], b = p[2];
  return r > 90 && r - g > 35 && g - b > 25;
}

struct OrangeStats {
  int count = 0;                  // orange pixels in the image
  double mean_x = 0, mean_y = 0;  // their centroid (pixels)
};
inline OrangeStats CountOrange(const unsigned char* rgb, int width, int height) {
  OrangeStats s;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (Orange(rgb + 3 * (y * width + x))) {
        ++s.count;
        s.mean_x += x;
        s.mean_y += y;
      }
    }
  }
  if (s.count) {
    s.mean_x /= s.count;
    s.mean_y /= s.count;
  }
  return s;
}

}  // namespace dexmpc::render_test
