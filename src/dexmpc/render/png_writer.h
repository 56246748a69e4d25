// Writes RGB images as PNG files, without zlib: the image data goes into "stored"
// (uncompressed) deflate blocks, with the CRC32 and Adler-32 checksums PNG and zlib require.
// Files are ~3 bytes per pixel (2.8 MB for 1280x720): meant for screenshots, not archives.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dexmpc {

// The PNG encoding of a width x height RGB image (3 bytes per pixel, top row first).
// Throws std::invalid_argument when the size is not positive.
std::vector<uint8_t> EncodePng(const uint8_t* rgb, int width, int height);

// EncodePng written to path. Throws RenderError when the file cannot be written.
void WritePng(const std::string& path, const uint8_t* rgb, int width, int height);

// CRC-32 (ISO-HDLC, as PNG uses) of n bytes, continuing from crc (0 to start).
uint32_t Crc32(const uint8_t* bytes, size_t n, uint32_t crc = 0);

}  // namespace dexmpc
