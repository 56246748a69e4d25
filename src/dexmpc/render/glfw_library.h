// GLFW's process-wide initialisation, shared by every window of the rendering layer.
//
// glfwInit/glfwTerminate are global: a GlfwLibrary keeps GLFW initialised while any instance
// exists, so an offscreen renderer and a viewer can live side by side. GLFW, and therefore every
// class of the rendering layer that owns a window or a GL context, must be used from the thread
// that created it (the main thread for the viewer).
#pragma once

#include <string>

namespace dexmpc {

class GlfwLibrary {
 public:
  // Initialises GLFW if no other instance did. Throws RenderError with GLFW's message (and a
  // hint to use xvfb-run when there is no display) when it cannot.
  GlfwLibrary();
  ~GlfwLibrary();
  GlfwLibrary(const GlfwLibrary&) = delete;
  GlfwLibrary& operator=(const GlfwLibrary&) = delete;

  // GLFW's last error message since the last call (empty if none), for error reports.
  static std::string TakeLastError();
};

// The hint appended to errors that come from a missing display or OpenGL.
inline constexpr const char* kDisplayHint =
    "no usable display: set DISPLAY to an X server with OpenGL (GLX), or run headless under "
    "xvfb-run -a -s \"-screen 0 1280x1024x24\"";

}  // namespace dexmpc
