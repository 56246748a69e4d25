/// \file
/// A FrameSink that renders the world with the plan's trace off-screen and writes an mp4.
#pragma once

#include <memory>
#include <string>

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/render/offscreen_renderer.h"
#include "dexmpc/render/plan_trace.h"
#include "dexmpc/render/video_writer.h"

namespace dexmpc {

struct VideoRecorderSettings {
  int width = 640;   ///< pixels (even)
  int height = 360;  ///< pixels (even)
  double fps = 30;   ///< frames per second of simulated time
};

class VideoRecorder : public FrameSink {
 public:
  /// world: the model rendered; planning: the model the plan's states belong to. Throws
  /// RenderError without a display (run under xvfb-run) and InputError when ffmpeg fails.
  VideoRecorder(const std::string& path, const mjModel* world, const Task& planning,
                const VideoRecorderSettings& settings = {});
  double frame_period() const override { return 1.0 / settings_.fps; }
  void Frame(const mjData* world, const Policy* policy, const double target[3]) override;
  /// Finishes the file (checks ffmpeg's exit status).
  void Close();
  int frames() const { return frames_; }

 private:
  VideoRecorderSettings settings_;
  OffscreenRenderer renderer_;
  PlanTrace trace_;
  VideoWriter writer_;
  int frames_ = 0;
};

}  // namespace dexmpc
