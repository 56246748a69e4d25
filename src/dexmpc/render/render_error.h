/// \file
/// The error of the rendering layer: no display, no OpenGL, an unusable size, ffmpeg missing or
/// failing, a file that cannot be written. Its what() says what failed and, when known, how to
/// fix it (e.g. "run under xvfb-run").
#pragma once

#include <stdexcept>
#include <string>

namespace dexmpc {

class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace dexmpc
