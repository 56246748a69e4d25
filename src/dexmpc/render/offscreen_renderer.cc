#include "dexmpc/render/offscreen_renderer.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include <GLFW/glfw3.h>

#include "dexmpc/render/plan_trace.h"
#include "dexmpc/render/render_error.h"

namespace dexmpc {
namespace {

// Throws RenderError when the current GL context cannot hold a width x height framebuffer.
// (GL is reached through GLFW: nothing links libGL.)
void CheckSize(int width, int height) {
  using GetIntegerv = void (*)(unsigned, int*);
  const auto get = reinterpret_cast<GetIntegerv>(glfwGetProcAddress("glGetIntegerv"));
  if (!get) return;
  int renderbuffer = 0;
  int viewport[2] = {0, 0};
  get(0x84E8, &renderbuffer);  // GL_MAX_RENDERBUFFER_SIZE
  get(0x0D3A, viewport);       // GL_MAX_VIEWPORT_DIMS
  const int max_width = std::min(renderbuffer, viewport[0]);
  const int max_height = std::min(renderbuffer, viewport[1]);
  if (max_width > 0 && max_height > 0 && (width > max_width || height > max_height)) {
    throw RenderError("OffscreenRenderer: a " + std::to_string(width) + "x" +
                      std::to_string(height) + " frame is larger than this OpenGL allows (" +
                      std::to_string(max_width) + "x" + std::to_string(max_height) + ")");
  }
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(const mjModel* m, const OffscreenSettings& settings)
    : model_(m), width_(settings.width), height_(settings.height) {
  InstallErrorHandler();
  if (!m) throw RenderError("OffscreenRenderer: no model");
  if (width_ <= 0 || height_ <= 0) {
    throw RenderError("OffscreenRenderer: the frame size must be positive, not " +
                      std::to_string(width_) + "x" + std::to_string(height_));
  }
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  ApplyCamera(settings.camera, &camera_);
  mjv_defaultOption(&option_);
  try {
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_FALSE);
    window_ = glfwCreateWindow(64, 64, "dexmpc offscreen", nullptr, nullptr);
    if (!window_) {
      throw RenderError(
          "OffscreenRenderer: cannot create a hidden window with an OpenGL context (" +
          GlfwLibrary::TakeLastError() + "); " + kDisplayHint);
    }
    MakeCurrent();
    CheckSize(width_, height_);

    // mjr_makeContext sizes the offscreen buffer from the model's <visual>: raise it in a copy
    // of the model when a larger frame or other multisampling is asked for
    ModelPtr raised;
    const mjModel* context_model = m;
    if (width_ > m->vis.global.offwidth || height_ > m->vis.global.offheight ||
        (settings.samples >= 0 && settings.samples != m->vis.quality.offsamples) ||
        (settings.shadow_size > 0 && settings.shadow_size != m->vis.quality.shadowsize)) {
      raised = CopyModel(m);
      raised->vis.global.offwidth = std::max(width_, m->vis.global.offwidth);
      raised->vis.global.offheight = std::max(height_, m->vis.global.offheight);
      if (settings.samples >= 0) raised->vis.quality.offsamples = settings.samples;
      if (settings.shadow_size > 0) raised->vis.quality.shadowsize = settings.shadow_size;
      context_model = raised.get();
    }
    mjv_makeScene(m, &scene_, settings.max_geoms);
    if (settings.shadow_size == 0) scene_.flags[mjRND_SHADOW] = 0;
    try {
      mjr_makeContext(context_model, &context_, mjFONTSCALE_150);
    } catch (const std::runtime_error& e) {
      throw RenderError(std::string("OffscreenRenderer: cannot create MuJoCo's OpenGL context (") +
                        e.what() + ")");
    }
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    if (context_.currentBuffer != mjFB_OFFSCREEN) {
      throw RenderError(
          "OffscreenRenderer: this OpenGL implementation has no offscreen framebuffer (FBO)");
    }
    if (context_.offWidth < width_ || context_.offHeight < height_) {
      throw RenderError("OffscreenRenderer: asked for " + std::to_string(width_) + "x" +
                        std::to_string(height_) + " but the offscreen buffer is " +
                        std::to_string(context_.offWidth) + "x" +
                        std::to_string(context_.offHeight));
    }
    if (const int error = mjr_getError()) {
      throw RenderError("OffscreenRenderer: OpenGL error " + std::to_string(error) +
                        " while creating the context");
    }
  } catch (...) {
    Free();
    throw;
  }
  data_ = MakeData(m);
  rgb_.assign(static_cast<size_t>(3) * width_ * height_, 0);
  readback_.assign(rgb_.size(), 0);
}

OffscreenRenderer::~OffscreenRenderer() { Free(); }

void OffscreenRenderer::Free() {
  mjv_freeScene(&scene_);
  if (window_) {
    // GL objects are freed with the context current; without a window none were made
    MakeCurrent();
    mjr_freeContext(&context_);
    glfwMakeContextCurrent(nullptr);
    glfwDestroyWindow(window_);
    window_ = nullptr;
  }
}

void OffscreenRenderer::MakeCurrent() const {
  if (glfwGetCurrentContext() != window_) glfwMakeContextCurrent(window_);
}

void OffscreenRenderer::UpdateScene(const mjData* d) {
  mj_copyData(data_.get(), model_, d);
  mjv_updateScene(model_, data_.get(), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
}

const std::vector<unsigned char>& OffscreenRenderer::RenderScene(const char* overlay) {
  MakeCurrent();
  // another context (e.g. a viewer's) may have been current: select our buffer again
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  if (overlay && *overlay)
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, overlay, nullptr, &context_);
  mjr_readPixels(readback_.data(), nullptr, viewport, &context_);
  const size_t row = static_cast<size_t>(3) * width_;
  for (int r = 0; r < height_; ++r) {
    std::memcpy(rgb_.data() + r * row, readback_.data() + (height_ - 1 - r) * row, row);
  }
  return rgb_;
}

const std::vector<unsigned char>& OffscreenRenderer::Render(const mjData* d, const PlanTrace* trace,
                                                            const char* overlay) {
  UpdateScene(d);
  if (trace) trace->AddTo(&scene_);
  return RenderScene(overlay);
}

}  // namespace dexmpc
