#include "core/reconstruction/jpeg_decoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/synth/jpeg_exif_writer.h"
#include "tests/support/test_support.h"

namespace asbuilt::reconstruction {
namespace {

// A smooth colour gradient survives JPEG at quality 95 within a few levels.
std::vector<uint8_t> Gradient(int w, int h) {
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = rgb.data() + 3 * (static_cast<size_t>(y) * w + x);
      p[0] = static_cast<uint8_t>(255 * x / (w - 1)), p[1] = static_cast<uint8_t>(255 * y / (h - 1)), p[2] = 128;
    }
  }
  return rgb;
}

std::string WriteJpeg(const asbuilt::testing::TempDir& dir, int w, int h) {
  const std::vector<uint8_t> rgb = Gradient(w, h);
  synth::JpegImage image;
  image.width = w, image.height = h, image.rgb = rgb, image.quality = 95;
  const std::string path = dir.File("g.jpg");
  EXPECT_TRUE(synth::WriteJpegFile(image, path).ok());
  return path;
}

TEST(JpegDecoderTest, DecodesWhatWasEncoded) {
  asbuilt::testing::TempDir dir;
  const std::string path = WriteJpeg(dir, 64, 48);
  auto image = DecodeJpegFile(path);
  ASSERT_TRUE(image.ok()) << image.error().ToString();
  ASSERT_EQ(image->width, 64);
  ASSERT_EQ(image->height, 48);
  const std::vector<uint8_t> truth = Gradient(64, 48);
  int worst = 0;
  for (size_t i = 0; i < truth.size(); ++i) worst = std::max(worst, std::abs(int(truth[i]) - int(image->pixels[i])));
  EXPECT_LE(worst, 12);
}

TEST(JpegDecoderTest, ScalesDownByPowersOfTwoNotBelowTheMinimum) {
  asbuilt::testing::TempDir dir;
  const std::string path = WriteJpeg(dir, 640, 480);
  EXPECT_EQ(DecodeJpegFile(path, 300)->width, 320);  // 1/2: 320 >= 300, 1/4 would be 160
  EXPECT_EQ(DecodeJpegFile(path, 100)->width, 160);
  EXPECT_EQ(DecodeJpegFile(path, 10)->width, 80);    // 1/8 at most
  EXPECT_EQ(DecodeJpegFile(path, 0)->width, 640);
  EXPECT_EQ(DecodeJpegFile(path, 1000)->width, 640);
}

TEST(JpegDecoderTest, CorruptAndMissingFilesNameTheFile) {
  asbuilt::testing::TempDir dir;
  const std::string path = WriteJpeg(dir, 64, 48);
  const std::string bytes = asbuilt::testing::ReadFile(path);
  asbuilt::testing::WriteFile(dir.File("cut.jpg"), bytes.substr(0, bytes.size() / 2));
  auto cut = DecodeJpegFile(dir.File("cut.jpg"));
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(cut.error().message.find("cut.jpg: corrupt JPEG"), std::string::npos) << cut.error().message;
  asbuilt::testing::WriteFile(dir.File("text.jpg"), "not a jpeg at all");
  EXPECT_EQ(DecodeJpegFile(dir.File("text.jpg")).error().code, ErrorCode::kInvalidData);
  EXPECT_EQ(DecodeJpegFile(dir.File("none.jpg")).error().code, ErrorCode::kNotFound);
}

}  // namespace
}  // namespace asbuilt::reconstruction
