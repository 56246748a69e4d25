#include "dexmpc/render/glfw_library.h"

#include <mutex>

#include <GLFW/glfw3.h>

#include "dexmpc/render/render_error.h"

namespace dexmpc {
namespace {

std::mutex mutex;
bool initialised = false;  // guarded by mutex
std::string last_error;    // GLFW's last message (GLFW calls back on its one thread)

void OnGlfwError(int code, const char* description) {
  last_error = "GLFW error " + std::to_string(code) + ": " + (description ? description : "");
}

}  // namespace

GlfwLibrary::GlfwLibrary() {
  std::lock_guard<std::mutex> lock(mutex);
  if (initialised) return;
  glfwSetErrorCallback(OnGlfwError);
  last_error.clear();
  if (glfwInit() != GLFW_TRUE) {
    const std::string message = last_error.empty() ? "glfwInit failed" : last_error;
    last_error.clear();
    throw RenderError("cannot initialise GLFW (" + message + "); " + kDisplayHint);
  }
  initialised = true;
}

std::string GlfwLibrary::TakeLastError() {
  std::string message;
  message.swap(last_error);
  return message;
}

}  // namespace dexmpc
