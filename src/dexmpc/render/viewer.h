/// \file
/// A live window over GLFW that draws a ViewerSource with MuJoCo's renderer and lets the user
/// drive it, like MuJoCo's simulate:
///
/// ```
///   space              pause / resume
///   right arrow        when paused: one step (one model timestep); running: target +x
///   left/right arrow   move the target along world -x / +x (shift+right: +x also when paused)
///   up/down arrow      move the target along world +y / -y
///   page up/down       move the target along world +z / -z
///   backspace          reset
///   escape             quit
///   mouse              left drag: rotate the camera (shift: about the vertical), right drag:
///                      translate (shift: horizontally), middle drag or wheel: zoom;
///                      double-click (ctrl or not): select the body under the cursor (on
///                      nothing: deselect); right double-click: look at the point under it;
///                      ctrl+left drag: rotate the selected body, ctrl+right drag: translate it
///                      (ctrl+shift+right: horizontally) (mjvPerturb via ApplyPerturbation)
/// ```
///
/// Needs a display (X11; headless: xvfb-run -a -s "-screen 0 1280x1024x24"). Use from the main
/// thread. docs/rendering.md has the details.
#pragma once

#include <exception>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/core/model.h"
#include "dexmpc/render/camera.h"
#include "dexmpc/render/glfw_library.h"

struct GLFWwindow;

namespace dexmpc {

class ViewerSource;

struct ViewerSettings {
  int width = 1280;              ///< initial window width (pixels)
  int height = 720;              ///< initial window height (pixels)
  std::string title = "dexmpc";  ///< window title
  CameraSettings camera;         ///< initial free camera
  int max_frames = 0;            ///< --frames N: quit after N rendered frames; 0: until closed
  std::string screenshot;        ///< --screenshot PATH: PNG of the last frame on quitting
  bool start_paused = false;     ///< --paused: start paused
  double realtime_factor = 1.0;  ///< simulated seconds per wall-clock second
  double max_advance = 0.1;      ///< most simulated time per frame (s): slow frames do not jump
  double target_step = 0.005;    ///< target move per key press (m)
  int samples = 4;               ///< window multisampling (falls back to none if unavailable)
  bool shadows = true;           ///< draw shadows (off: about twice as fast with software GL)
  bool vsync = true;             ///< wait for the display's refresh on each frame
  int max_geoms = 4000;          ///< the scene's capacity: model geoms plus the plan trace
};

class Viewer {
 public:
  /// Opens the window and MuJoCo's GL context for source->model(). source must outlive the
  /// viewer. Throws RenderError when there is no display or no usable OpenGL.
  Viewer(ViewerSource* source, const ViewerSettings& settings = {});
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  /// Runs frames until escape, the window closing, or max_frames frames; then writes the
  /// screenshot if settings.screenshot is set. Returns the number of frames rendered.
  int Run();

  /// One frame: events, perturbation, Advance (or pending single steps), draw, swap. Returns
  /// false when the viewer should quit.
  bool Frame();

  /// Draws the last frame's scene again and writes it as a PNG (a valid PNG of the window's
  /// framebuffer size). Throws RenderError when the file cannot be written.
  void Screenshot(const std::string& path);

  /// Keys and mouse as GLFW reports them (the window's callbacks call these; public for tests
  /// and scripted use). key, button, action, mods: GLFW's codes; x, y: window coordinates.
  void OnKey(int key, int action, int mods);
  void OnMouseButton(int button, int action, int mods, double x, double y);
  void OnMouseMove(double x, double y);
  void OnScroll(double dy);

  int frames() const { return frames_; }
  bool paused() const { return paused_; }
  bool quit_requested() const { return quit_; }
  int selected_body() const { return perturb_.select; }
  mjvCamera* camera() { return &camera_; }
  mjvOption* option() { return &option_; }

 private:
  void Draw();  // renders scene_ and the overlays into the back buffer
  void Select(int button, double x, double y);
  void Free();
  // Calls f, keeping an exception for Frame to rethrow (none may cross GLFW's C frames).
  template <typename F>
  void Guarded(F&& f);

  GlfwLibrary glfw_;  // first member: GLFW is initialised before anything else
  ViewerSource* source_;
  const ViewerSettings settings_;
  const mjModel* model_;
  DataPtr view_;  // the copy of the source's data that is drawn (and selected in)
  GLFWwindow* window_ = nullptr;
  mjvScene scene_;
  mjrContext context_;
  mjvCamera camera_;
  mjvOption option_;
  mjvPerturb perturb_;

  bool paused_;
  bool quit_ = false;
  int step_requests_ = 0;
  int frames_ = 0;
  double last_time_ = 0;  // glfwGetTime() of the last frame
  double fps_ = 0;        // frames per second, 0 until known
  double fps_window_start_ = 0;
  int fps_window_frames_ = 0;
  bool button_left_ = false, button_right_ = false, button_middle_ = false;
  int button_mods_ = 0;  // the modifier keys when the last button went down
  double last_x_ = 0, last_y_ = 0;
  int last_click_button_ = -1;
  double last_click_time_ = -1;
  std::string overlay_, names_, values_, status_;  // reused text buffers
  std::vector<unsigned char> pixels_;              // screenshot buffers
  std::vector<unsigned char> flipped_;
  std::exception_ptr pending_error_;  // thrown in a GLFW callback, rethrown by Frame
};

}  // namespace dexmpc
