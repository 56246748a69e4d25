#include "dexmpc/render/png_writer.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "dexmpc/render/render_error.h"

namespace dexmpc {
namespace {

constexpr std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}
constexpr std::array<uint32_t, 256> kCrcTable = MakeCrcTable();

void PutU32(std::vector<uint8_t>* out, uint32_t v) {
  out->push_back(static_cast<uint8_t>(v >> 24));
  out->push_back(static_cast<uint8_t>(v >> 16));
  out->push_back(static_cast<uint8_t>(v >> 8));
  out->push_back(static_cast<uint8_t>(v));
}

// Appends a chunk: length, type, data, CRC of type and data.
void PutChunk(std::vector<uint8_t>* out, const char type[4], const std::vector<uint8_t>& data) {
  PutU32(out, static_cast<uint32_t>(data.size()));
  const size_t type_at = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), data.begin(), data.end());
  PutU32(out, Crc32(out->data() + type_at, 4 + data.size()));
}

}  // namespace

uint32_t Crc32(const uint8_t* bytes, size_t n, uint32_t crc) {
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = kCrcTable[(crc ^ bytes[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

std::vector<uint8_t> EncodePng(const uint8_t* rgb, int width, int height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("EncodePng: the image size must be positive, not " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  const size_t row = static_cast<size_t>(3) * width;
  // the filtered image: each row is filter type 0 (none) and the row's bytes
  std::vector<uint8_t> raw;
  raw.reserve((row + 1) * height);
  for (int r = 0; r < height; ++r) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb + r * row, rgb + (r + 1) * row);
  }

  // zlib stream: header (deflate, 32K window, no dictionary, check bits), stored blocks of at
  // most 65535 bytes, Adler-32 of the uncompressed data
  std::vector<uint8_t> zlib;
  const size_t blocks = (raw.size() + 65534) / 65535;
  zlib.reserve(raw.size() + 5 * blocks + 6);
  zlib.push_back(0x78);
  zlib.push_back(0x01);
  uint32_t a = 1, b = 0;
  for (size_t at = 0; at < raw.size();) {
    const size_t n = std::min<size_t>(65535, raw.size() - at);
    const bool last = at + n == raw.size();
    zlib.push_back(last ? 1 : 0);  // BFINAL, BTYPE 00 (stored)
    zlib.push_back(static_cast<uint8_t>(n));
    zlib.push_back(static_cast<uint8_t>(n >> 8));
    zlib.push_back(static_cast<uint8_t>(~n));
    zlib.push_back(static_cast<uint8_t>(~n >> 8));
    zlib.insert(zlib.end(), raw.begin() + at, raw.begin() + at + n);
    for (size_t i = at; i < at + n; ++i) {
      a = (a + raw[i]) % 65521;
      b = (b + a) % 65521;
    }
    at += n;
  }
  PutU32(&zlib, (b << 16) | a);

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> header;
  PutU32(&header, static_cast<uint32_t>(width));
  PutU32(&header, static_cast<uint32_t>(height));
  header.insert(header.end(),
                {8, 2, 0, 0, 0});  // 8 bits, truecolour, deflate, no filter, no interlace
  PutChunk(&png, "IHDR", header);
  PutChunk(&png, "IDAT", zlib);
  PutChunk(&png, "IEND", {});
  return png;
}

void WritePng(const std::string& path, const uint8_t* rgb, int width, int height) {
  const std::vector<uint8_t> png = EncodePng(rgb, width, height);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) throw RenderError("cannot write " + path + ": " + std::strerror(errno));
  const bool written = std::fwrite(png.data(), 1, png.size(), file) == png.size();
  const int error = errno;
  if (std::fclose(file) != 0 || !written) {
    throw RenderError("cannot write " + path + ": " + std::strerror(written ? errno : error));
  }
}

}  // namespace dexmpc
