#include "dexmpc/experiments/video_recorder.h"

#include <filesystem>

namespace dexmpc {
namespace {

OffscreenSettings RendererSettings(const VideoRecorderSettings& s) {
  OffscreenSettings o;
  o.width = s.width;
  o.height = s.height;
  o.samples = 0;      // software GL: multisampling and shadows triple the cost of a frame
  o.shadow_size = 0;
  return o;
}

VideoSettings WriterSettings(const VideoRecorderSettings& s) {
  VideoSettings v;
  v.width = s.width;
  v.height = s.height;
  v.fps = s.fps;
  return v;
}

// The path, with its folder created (the log folder may not exist yet).
const std::string& WithFolder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!parent.empty()) std::filesystem::create_directories(parent, error);
  return path;
}

}  // namespace

VideoRecorder::VideoRecorder(const std::string& path, const mjModel* world, const Task& planning,
                             const VideoRecorderSettings& settings)
    : settings_(settings),
      renderer_(world, RendererSettings(settings)),
      trace_(planning.model.get(), planning.platform),
      writer_(WithFolder(path), WriterSettings(settings)) {}

void VideoRecorder::Frame(const mjData* world, const Policy* policy, const double target[3]) {
  if (policy && !policy->empty()) {
    trace_.Update(*policy, target);
  } else {
    trace_.Clear();
  }
  writer_.Write(renderer_.Render(world, &trace_));
  ++frames_;
}

void VideoRecorder::Close() { writer_.Close(); }

}  // namespace dexmpc
