/// \file
/// GLFW's process-wide initialisation, shared by every window of the rendering layer.
///
/// The first GlfwLibrary to be constructed initialises GLFW (glfwInit); GLFW then stays
/// initialised until the process exits: glfwTerminate is never called, as in MuJoCo's own
/// samples on Linux (terminating crashes some drivers, and unloading the GL driver makes its
/// internal allocations show up as leaks under LeakSanitizer). A failed initialisation (e.g. no
/// DISPLAY) is retried by the next construction.
///
/// GLFW, and therefore every class of the rendering layer that owns a window or a GL context,
/// must be used from one thread: the one that created it (the main thread for the viewer).
#pragma once

#include <string>

namespace dexmpc {

class GlfwLibrary {
 public:
  /// Initialises GLFW unless it is already. Throws RenderError with GLFW's message and a hint
  /// to use xvfb-run when it cannot (no display).
  GlfwLibrary();
  GlfwLibrary(const GlfwLibrary&) = delete;
  GlfwLibrary& operator=(const GlfwLibrary&) = delete;

  /// GLFW's last error message since the last call (empty if none), for error reports.
  static std::string TakeLastError();
};

/// The hint appended to errors that come from a missing display or OpenGL.
inline constexpr const char* kDisplayHint =
    "no usable display: set DISPLAY to an X server with OpenGL (GLX), or run headless under "
    "xvfb-run -a -s \"-screen 0 1280x1024x24\"";

}  // namespace dexmpc
