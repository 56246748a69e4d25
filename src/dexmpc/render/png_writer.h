/// \file
/// Writes RGB images as PNG files, through libpng (Debian's libpng-dev) and its simplified API.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dexmpc {

/// The PNG encoding of a width x height RGB image (3 bytes per pixel, top row first).
/// Throws std::invalid_argument when the size is not positive, RenderError when libpng fails.
std::vector<uint8_t> EncodePng(const uint8_t* rgb, int width, int height);

/// EncodePng written to path. Throws RenderError when the file cannot be written.
void WritePng(const std::string& path, const uint8_t* rgb, int width, int height);

}  // namespace dexmpc
