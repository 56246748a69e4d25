/// \file
/// The viewer's command-line options, for programs that open a Viewer:
/// ```
///   --frames N         quit after N rendered frames (ViewerSettings::max_frames)
///   --screenshot PATH  write a PNG of the last frame on quitting (ViewerSettings::screenshot)
///   --paused           start paused (ViewerSettings::start_paused)
/// ```
#pragma once

#include <string>
#include <vector>

#include "dexmpc/render/viewer.h"

namespace dexmpc {

/// Applies the options above found in args to settings and returns the other arguments, in
/// order. Throws InputError("command line", option, problem) for a missing or bad value.
std::vector<std::string> ParseViewerOptions(const std::vector<std::string>& args,
                                            ViewerSettings* settings);

}  // namespace dexmpc
