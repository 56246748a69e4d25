/// \file
/// Renders a model's state into an RGB buffer without showing a window: a hidden GLFW window
/// provides the OpenGL context, MuJoCo renders into its offscreen framebuffer.
///
/// Needs a display (X11): headless, run under xvfb-run -a -s "-screen 0 1280x1024x24".
/// Use from one thread (the one that created it).
#pragma once

#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/core/model.h"
#include "dexmpc/render/camera.h"
#include "dexmpc/render/glfw_library.h"

struct GLFWwindow;

namespace dexmpc {

class PlanTrace;

struct OffscreenSettings {
  int width = 1280;       ///< frame width (pixels); > the model's offwidth raises it in a copy
  int height = 720;       ///< frame height (pixels); > the model's offheight raises it likewise
  int samples = -1;       ///< multisampling of the offscreen buffer; -1: the model's offsamples
  int shadow_size = -1;   ///< shadow map size (pixels); -1: the model's shadowsize; 0: no
                          ///< shadows (about half the frame time with software OpenGL)
  CameraSettings camera;  ///< the initial free camera (camera() changes it later)
  int max_geoms = 2000;   ///< the scene's capacity: the model's geoms plus extras (plan trace)
};

class OffscreenRenderer {
 public:
  /// Creates the hidden window, the scene and MuJoCo's GL context for m (which must outlive the
  /// renderer). Throws RenderError when there is no display or no usable OpenGL, or when the
  /// size is not positive or larger than the GL implementation allows.
  explicit OffscreenRenderer(const mjModel* m, const OffscreenSettings& settings = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Updates the scene from d (a state of the model given to the constructor). d is copied into
  /// a private mjData first (mj_copyData): the caller's data is never written.
  void UpdateScene(const mjData* d);

  /// The scene after UpdateScene, to add extra geoms (e.g. PlanTrace::AddTo) before RenderScene.
  mjvScene* scene() { return &scene_; }

  /// Renders the scene, draws overlay (if not null) in the top-left corner and reads the frame
  /// back into rgb(). Returns rgb(). No allocation.
  const std::vector<unsigned char>& RenderScene(const char* overlay = nullptr);

  /// UpdateScene(d), trace->AddTo(scene()) when trace is not null, RenderScene(overlay).
  const std::vector<unsigned char>& Render(const mjData* d, const PlanTrace* trace = nullptr,
                                           const char* overlay = nullptr);

  /// The last frame: width() x height() pixels of 3 bytes (RGB), top row first.
  const std::vector<unsigned char>& rgb() const { return rgb_; }
  int width() const { return width_; }
  int height() const { return height_; }

  mjvCamera* camera() { return &camera_; }  ///< the free camera, changeable between frames
  mjvOption* option() { return &option_; }  ///< visualisation options (geom groups, flags)
  const mjModel* model() const { return model_; }

 private:
  void MakeCurrent() const;
  void Free();

  GlfwLibrary glfw_;  // first member: GLFW is initialised before anything else
  const mjModel* model_;
  const int width_, height_;
  DataPtr data_;  // the private copy of the state drawn
  GLFWwindow* window_ = nullptr;
  mjvScene scene_;
  mjrContext context_;
  mjvCamera camera_;
  mjvOption option_;
  std::vector<unsigned char> rgb_;       // top row first
  std::vector<unsigned char> readback_;  // as OpenGL reads it: bottom row first
};

}  // namespace dexmpc
