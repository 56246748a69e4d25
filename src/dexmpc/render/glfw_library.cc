#include "dexmpc/render/glfw_library.h"

#include <GLFW/glfw3.h>

#include <mutex>

#include "dexmpc/render/render_error.h"

namespace dexmpc {
namespace {

std::mutex mutex;
int users = 0;           // instances alive; guarded by mutex
std::string last_error;  // GLFW's last message; guarded by mutex

void OnGlfwError(int code, const char* description) {
  // called by GLFW on the thread of the failing call, which may already hold mutex (glfwInit)
  last_error = "GLFW error " + std::to_string(code) + ": " + (description ? description : "");
}

}  // namespace

GlfwLibrary::GlfwLibrary() {
  std::lock_guard<std::mutex> lock(mutex);
  if (users == 0) {
    glfwSetErrorCallback(OnGlfwError);
    last_error.clear();
    if (glfwInit() != GLFW_TRUE) {
      const std::string message = last_error.empty() ? "glfwInit failed" : last_error;
      last_error.clear();
      throw RenderError("cannot initialise GLFW (" + message + "); " + kDisplayHint);
    }
  }
  ++users;
}

GlfwLibrary::~GlfwLibrary() {
  std::lock_guard<std::mutex> lock(mutex);
  if (--users == 0) glfwTerminate();
}

std::string GlfwLibrary::TakeLastError() {
  std::lock_guard<std::mutex> lock(mutex);
  std::string message;
  message.swap(last_error);
  return message;
}

}  // namespace dexmpc
