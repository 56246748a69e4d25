#include "dexmpc/render/viewer_options.h"

#include <cstdlib>

#include "dexmpc/core/error.h"

namespace dexmpc {

std::vector<std::string> ParseViewerOptions(const std::vector<std::string>& args,
                                            ViewerSettings* settings) {
  std::vector<std::string> rest;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw InputError("command line", arg, "needs a value");
      return args[++i];
    };
    if (arg == "--frames") {
      const std::string& text = value();
      char* end = nullptr;
      const long frames = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || frames < 0 || frames > 1000000000) {
        throw InputError("command line", arg, "'" + text + "' is not a frame count (>= 0)");
      }
      settings->max_frames = static_cast<int>(frames);
    } else if (arg == "--screenshot") {
      settings->screenshot = value();
      if (settings->screenshot.empty()) throw InputError("command line", arg, "empty path");
    } else if (arg == "--paused") {
      settings->start_paused = true;
    } else {
      rest.push_back(arg);
    }
  }
  return rest;
}

}  // namespace dexmpc
