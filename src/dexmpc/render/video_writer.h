/// \file
/// Writes RGB frames to a video file (H.264 in mp4) through an ffmpeg child process:
/// ```
///   ffmpeg -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i - -pix_fmt yuv420p -c:v libx264 ... PATH
/// ```
/// Frames go to ffmpeg's stdin; its exit status is checked on Close.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace dexmpc {

struct VideoSettings {
  int width = 1280;                 ///< frame width (pixels; even, as yuv420p needs)
  int height = 720;                 ///< frame height (pixels; even)
  double fps = 30;                  ///< frames per second of the video
  int crf = 20;                     ///< x264 quality: 0 lossless .. 51 worst (18-23 look good)
  std::string preset = "veryfast";  ///< x264 speed/size trade-off (ultrafast .. veryslow)
  std::string ffmpeg = "ffmpeg";    ///< the ffmpeg executable (a name is looked up on PATH)
};

class VideoWriter {
 public:
  /// Starts ffmpeg writing path (overwritten). Throws RenderError when the settings are not
  /// usable, path cannot be written, or ffmpeg cannot be started (not installed).
  VideoWriter(const std::string& path, const VideoSettings& settings = {});
  /// Closes if Close was not called; an error is then printed to stderr, not thrown.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends one frame: width x height RGB pixels (3 bytes each), top row first. Throws
  /// RenderError with ffmpeg's message when ffmpeg has stopped. No allocation.
  void Write(const unsigned char* rgb);
  /// The same, checking the frame's size.
  void Write(const std::vector<unsigned char>& rgb);

  /// Ends the video and waits for ffmpeg. Throws RenderError with ffmpeg's message when it
  /// failed (non-zero exit status). Idempotent.
  void Close();

  int frames() const { return frames_; }  ///< frames written
  const std::string& path() const { return path_; }
  const VideoSettings& settings() const { return settings_; }

 private:
  // Waits for ffmpeg; returns an error message, empty when it exited with status 0.
  std::string Wait();
  std::string FfmpegOutput() const;  // the tail of what ffmpeg wrote to stderr

  const std::string path_;
  const VideoSettings settings_;
  pid_t pid_ = -1;
  int input_ = -1;   // our end of ffmpeg's stdin
  int stderr_ = -1;  // the (unlinked) file ffmpeg's stderr goes to
  int frames_ = 0;
};

}  // namespace dexmpc
