// PNG files from the zlib-free encoder: structure, checksums, and ffmpeg's reading of them.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/render/png_writer.h"
#include "dexmpc/render/render_error.h"
#include "render_test_util.h"

namespace dexmpc {
namespace {

uint32_t U32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}

std::vector<uint8_t> TestImage(int width, int height) {
  std::vector<uint8_t> rgb(3 * width * height);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>(i * 7 + i / 5);
  return rgb;
}

TEST(PngWriterTest, Crc32MatchesTheStandardCheckValue) {
  const std::string text = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const uint8_t*>(text.data()), text.size()), 0xCBF43926u);
  // continued
  const uint32_t first = Crc32(reinterpret_cast<const uint8_t*>(text.data()), 4);
  EXPECT_EQ(Crc32(reinterpret_cast<const uint8_t*>(text.data()) + 4, 5, first), 0xCBF43926u);
}

// Parses the chunks, checks every CRC, inflates the stored blocks and checks Adler-32: the
// pixels come back unchanged.
TEST(PngWriterTest, EncodesChunksWithValidChecksumsAndStoredBlocks) {
  const int width = 200, height = 150;  // > 65535 bytes: several stored blocks
  const std::vector<uint8_t> rgb = TestImage(width, height);
  const std::vector<uint8_t> png = EncodePng(rgb.data(), width, height);
  const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  ASSERT_GT(png.size(), 8u);
  ASSERT_TRUE(std::equal(signature, signature + 8, png.begin()));

  std::vector<std::string> types;
  std::vector<uint8_t> idat;
  for (size_t at = 8; at < png.size();) {
    ASSERT_LE(at + 12, png.size());
    const uint32_t length = U32(&png[at]);
    ASSERT_LE(at + 12 + length, png.size());
    const std::string type(reinterpret_cast<const char*>(&png[at + 4]), 4);
    types.push_back(type);
    EXPECT_EQ(Crc32(&png[at + 4], 4 + length), U32(&png[at + 8 + length])) << type;
    if (type == "IHDR") {
      ASSERT_EQ(length, 13u);
      EXPECT_EQ(U32(&png[at + 8]), static_cast<uint32_t>(width));
      EXPECT_EQ(U32(&png[at + 12]), static_cast<uint32_t>(height));
      EXPECT_EQ(png[at + 16], 8);  // bit depth
      EXPECT_EQ(png[at + 17], 2);  // truecolour
    }
    if (type == "IDAT") idat.insert(idat.end(), &png[at + 8], &png[at + 8 + length]);
    at += 12 + length;
  }
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));

  ASSERT_GE(idat.size(), 6u);
  EXPECT_EQ((idat[0] * 256 + idat[1]) % 31, 0) << "zlib header check bits";
  std::vector<uint8_t> raw;
  size_t at = 2;
  for (bool last = false; !last;) {
    ASSERT_LE(at + 5, idat.size());
    last = idat[at] & 1;
    ASSERT_EQ(idat[at] >> 1, 0) << "not a stored block";
    const unsigned n = idat[at + 1] | (idat[at + 2] << 8);
    const unsigned complement = idat[at + 3] | (idat[at + 4] << 8);
    ASSERT_EQ(n ^ 0xFFFFu, complement);
    raw.insert(raw.end(), &idat[at + 5], &idat[at + 5 + n]);
    at += 5 + n;
  }
  ASSERT_EQ(at + 4, idat.size());
  uint32_t a = 1, b = 0;
  for (uint8_t v : raw) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  EXPECT_EQ(U32(&idat[at]), (b << 16) | a);
  ASSERT_EQ(raw.size(), static_cast<size_t>(height) * (3 * width + 1));
  for (int y = 0; y < height; ++y) {
    EXPECT_EQ(raw[y * (3 * width + 1)], 0) << "filter type";
    ASSERT_TRUE(std::equal(rgb.begin() + 3 * width * y, rgb.begin() + 3 * width * (y + 1),
                           raw.begin() + y * (3 * width + 1) + 1))
        << "row " << y;
  }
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
