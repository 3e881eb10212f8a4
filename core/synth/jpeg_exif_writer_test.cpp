#include "core/synth/jpeg_exif_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <jpeglib.h>

#include "core/image/jpeg_structure.h"
#include "tests/support/test_support.h"

namespace asbuilt::synth {
namespace {

std::vector<uint8_t> Gradient(int w, int h) {
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      p[0] = static_cast<uint8_t>(255 * x / (w - 1));
      p[1] = static_cast<uint8_t>(255 * y / (h - 1));
      p[2] = static_cast<uint8_t>(128 + 100 * std::sin(0.05 * (x + y)));
    }
  }
  return rgb;
}

// libjpeg's decoder, for the round trip.
std::vector<uint8_t> Decode(const std::vector<uint8_t>& bytes, int& w, int& h) {
  jpeg_decompress_struct info;
  jpeg_error_mgr err;
  info.err = jpeg_std_error(&err);
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  info.out_color_space = JCS_RGB;
  jpeg_start_decompress(&info);
  w = static_cast<int>(info.output_width);
  h = static_cast<int>(info.output_height);
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = rgb.data() + static_cast<size_t>(info.output_scanline) * w * 3;
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return rgb;
}

TEST(JpegExifWriter, EncodesAJpegThatDecodesToThePixels) {
  const std::vector<uint8_t> rgb = Gradient(200, 120);
  const std::vector<uint8_t> app1 = {'E', 'x', 'i', 'f', 0, 0, 'I', 'I', 42, 0, 8, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  auto bytes = EncodeJpeg({200, 120, rgb, 95, {app1}});
  ASSERT_TRUE(bytes.ok()) << bytes.error().ToString();
  auto structure = image::ParseJpegStructure(*bytes, "mem.jpg");
  ASSERT_TRUE(structure.ok()) << structure.error().ToString();
  EXPECT_EQ(structure->width, 200u);
  EXPECT_EQ(structure->height, 120u);
  EXPECT_TRUE(structure->has_exif);
  // The APP1 segment comes right after SOI.
  EXPECT_EQ((*bytes)[2], 0xff);
  EXPECT_EQ((*bytes)[3], 0xe1);
  int w = 0, h = 0;
  const std::vector<uint8_t> back = Decode(*bytes, w, h);
  ASSERT_EQ(w, 200);
  ASSERT_EQ(h, 120);
  double squared = 0.0;
  for (size_t i = 0; i < rgb.size(); ++i) squared += std::pow(double(rgb[i]) - back[i], 2);
  const double psnr = 10.0 * std::log10(255.0 * 255.0 / (squared / rgb.size()));
  EXPECT_GT(psnr, 35.0);
}

TEST(JpegExifWriter, BadImagesAndUnwritablePathsGiveClearErrors) {
  const std::vector<uint8_t> rgb = Gradient(20, 10);
  auto short_pixels = EncodeJpeg({21, 10, rgb, 90, {}});
  ASSERT_FALSE(short_pixels.ok());
  EXPECT_EQ(short_pixels.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(short_pixels.error().message.find("21 x 10"), std::string::npos);
  EXPECT_NE(EncodeJpeg({20, 10, rgb, 0, {}}).error().message.find("quality"), std::string::npos);
  EXPECT_NE(EncodeJpeg({20, 10, rgb, 90, {std::vector<uint8_t>(70000)}}).error().message.find("APP1"),
            std::string::npos);
  testing::TempDir dir;
  const std::string path = dir.File("no/such/folder/a.jpg");
  const Status s = WriteJpegFile({20, 10, rgb, 90, {}}, path);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kIoError);
  EXPECT_NE(s.error().message.find(path), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::synth
