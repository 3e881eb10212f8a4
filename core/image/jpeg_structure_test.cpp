#include "core/image/jpeg_structure.h"

#include <gtest/gtest.h>

#include "core/image/image_test_files.h"

namespace asbuilt::image {
namespace {

using testing::Bytes;
using testing::MakeJpeg;

TEST(ParseJpegStructure, ReadsTheFrameSizeAndFindsExif) {
  const Bytes plain = MakeJpeg(640, 480);
  auto s = ParseJpegStructure(plain, "a.jpg");
  ASSERT_TRUE(s.ok()) << s.error().ToString();
  EXPECT_EQ(s->width, 640u);
  EXPECT_EQ(s->height, 480u);
  EXPECT_FALSE(s->has_exif);
  EXPECT_GT(s->scan_offset, 0u);

  const Bytes with_exif = MakeJpeg(4000, 3000, testing::ExifSpec{.make = "Canon"});
  auto e = ParseJpegStructure(with_exif, "b.jpg");
  ASSERT_TRUE(e.ok()) << e.error().ToString();
  EXPECT_EQ(e->width, 4000u);
  EXPECT_EQ(e->height, 3000u);
  EXPECT_TRUE(e->has_exif);
}

TEST(ParseJpegStructure, EveryTruncationIsInvalidDataNamingTheFile) {
  const Bytes jpeg = MakeJpeg(64, 48, testing::ExifSpec{.make = "X"});
  // Cutting at any point must be detected: in a segment, in the scan header,
  // in the entropy-coded data (no EOI).
  for (size_t keep = 0; keep < jpeg.size(); ++keep) {
    const Bytes cut(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(keep));
    auto s = ParseJpegStructure(cut, "cut.jpg");
    ASSERT_FALSE(s.ok()) << "kept " << keep << " of " << jpeg.size();
    EXPECT_EQ(s.error().code, ErrorCode::kInvalidData);
    EXPECT_EQ(s.error().message.rfind("cut.jpg: byte ", 0), 0u) << s.error().message;
  }
}

TEST(ParseJpegStructure, RefusesNonJpegAndMisorderedSegments) {
  const Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  auto p = ParseJpegStructure(png, "x.png");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("not a JPEG"), std::string::npos);

  // SOS with no SOF before it.
  const Bytes no_frame = {0xFF, 0xD8, 0xFF, 0xDA, 0x00, 0x02, 0x00, 0xFF, 0xD9};
  auto f = ParseJpegStructure(no_frame, "f.jpg");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find("SOF"), std::string::npos) << f.error().message;

  // A segment length below 2.
  const Bytes bad_length = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x01, 0xFF, 0xD9};
  auto l = ParseJpegStructure(bad_length, "l.jpg");
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().message.find("byte 4"), std::string::npos) << l.error().message;

  auto empty = ParseJpegStructure({}, "e.jpg");
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().message.find("empty"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::image
