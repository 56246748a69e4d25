// PNG files through libpng: libpng and ffmpeg read the pixels back; errors are reported.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>

#include "dexmpc/render/png_writer.h"
#include "dexmpc/render/render_error.h"
#include "render_test_util.h"

namespace dexmpc {
namespace {

std::vector<uint8_t> TestImage(int width, int height) {
  std::vector<uint8_t> rgb(3 * width * height);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>(i * 7 + i / 5);
  return rgb;
}

// libpng reads the encoding back: an RGB image of the size, with the same pixels.
TEST(PngWriterTest, LibpngReadsThePixelsBack) {
  const int width = 200, height = 150;
  const std::vector<uint8_t> rgb = TestImage(width, height);
  const std::vector<uint8_t> png = EncodePng(rgb.data(), width, height);
  const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  ASSERT_GT(png.size(), 8u);
  EXPECT_TRUE(std::equal(signature, signature + 8, png.begin()));
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_memory(&image, png.data(), png.size())) << image.message;
  EXPECT_EQ(image.width, static_cast<png_uint_32>(width));
  EXPECT_EQ(image.height, static_cast<png_uint_32>(height));
  image.format = PNG_FORMAT_RGB;
  std::vector<uint8_t> back(PNG_IMAGE_SIZE(image));
  ASSERT_TRUE(png_image_finish_read(&image, nullptr, back.data(), 0, nullptr)) << image.message;
  EXPECT_EQ(back, rgb);
  // compressed: this image is smaller than its pixels
  EXPECT_LT(png.size(), rgb.size());
}

TEST(PngWriterTest, FfmpegReadsTheFileBack) {
  const std::string path = render_test::TempPath("image.png");
  const int width = 97, height = 61;  // odd sizes
  const std::vector<uint8_t> rgb = TestImage(width, height);
  WritePng(path, rgb.data(), width, height);
  const render_test::Image image = render_test::DecodeWithFfmpeg(path);
  EXPECT_EQ(image.width, width);
  EXPECT_EQ(image.height, height);
  EXPECT_EQ(image.rgb, rgb);
  std::filesystem::remove(path);
}

TEST(PngWriterTest, ReportsErrors) {
  const std::vector<uint8_t> rgb(3, 0);
  EXPECT_THROW(EncodePng(rgb.data(), 0, 1), std::invalid_argument);
  EXPECT_THROW(WritePng("/no/such/folder/image.png", rgb.data(), 1, 1), RenderError);
}

}  // namespace
}  // namespace dexmpc
