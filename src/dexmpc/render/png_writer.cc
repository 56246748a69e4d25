#include "dexmpc/render/png_writer.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "dexmpc/render/render_error.h"

namespace dexmpc {
namespace {

png_image RgbImage(int width, int height) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  return image;
}

}  // namespace

std::vector<uint8_t> EncodePng(const uint8_t* rgb, int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("EncodePng: the image size must be positive");
  png_image image = RgbImage(width, height);
  // the first call sizes the buffer, the second writes into it
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb, 0, nullptr)) {
    throw RenderError(std::string("PNG encoding failed: ") + image.message);
  }
  std::vector<uint8_t> png(size);
  if (!png_image_write_to_memory(&image, png.data(), &size, 0, rgb, 0, nullptr)) {
    throw RenderError(std::string("PNG encoding failed: ") + image.message);
  }
  png.resize(size);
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
