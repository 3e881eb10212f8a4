#include "server/inspect/content_sniffer.h"

#include <gtest/gtest.h>

#include <string>

namespace asbuilt::inspect {
namespace {

std::string TarHeader(bool with_magic) {
  std::string h(512, '\0');
  h.replace(0, 5, "a.jpg");
  h.replace(100, 7, "0000644");
  h.replace(124, 11, "00000000000");
  if (with_magic) h.replace(257, 6, std::string("ustar\0", 6));
  unsigned sum = 0;
  for (size_t i = 0; i < 512; ++i) sum += (i >= 148 && i < 156) ? 32u : static_cast<unsigned char>(h[i]);
  char checksum[8];
  std::snprintf(checksum, sizeof checksum, "%06o", sum);
  h.replace(148, 6, checksum);
  h[154] = '\0';
  h[155] = ' ';
  return h;
}

TEST(SniffBytes, RecognisesEachKind) {
  EXPECT_EQ(SniffBytes(""), ContentKind::kEmpty);
  EXPECT_EQ(SniffBytes("ply\nformat ascii 1.0\n"), ContentKind::kPly);
  EXPECT_EQ(SniffBytes("# .PCD v0.7\nVERSION 0.7\n"), ContentKind::kPcd);
  EXPECT_EQ(SniffBytes("VERSION .7\nFIELDS x y z\n"), ContentKind::kPcd);
  std::string las = "LASF" + std::string(200, '\0');
  EXPECT_EQ(SniffBytes(las), ContentKind::kLas);
  las[104] = static_cast<char>(0x83);
  EXPECT_EQ(SniffBytes(las), ContentKind::kLaz);
  EXPECT_EQ(SniffBytes("ASTM-E57"), ContentKind::kE57);
  EXPECT_EQ(SniffBytes(std::string("PK\x03\x04", 4)), ContentKind::kZip);
  EXPECT_EQ(SniffBytes("\x1F\x8B\x08"), ContentKind::kGzip);
  EXPECT_EQ(SniffBytes("BZh91AY"), ContentKind::kBzip2);
  EXPECT_EQ(SniffBytes(std::string("\xFD" "7zXZ\0", 6)), ContentKind::kXz);
  EXPECT_EQ(SniffBytes("\xFF\xD8\xFF\xE0"), ContentKind::kJpeg);
  EXPECT_EQ(SniffBytes("\x89PNG\r\n\x1A\n"), ContentKind::kPng);
  EXPECT_EQ(SniffBytes(std::string("II*\0", 4)), ContentKind::kTiff);
  EXPECT_EQ(SniffBytes(TarHeader(true)), ContentKind::kTar);
  EXPECT_EQ(SniffBytes(TarHeader(false)), ContentKind::kTar);  // v7 tar: checksum only
  std::string bad_sum = TarHeader(false);
  bad_sum[0] = 'b';
  EXPECT_NE(SniffBytes(bad_sum), ContentKind::kTar);
  EXPECT_EQ(SniffBytes("\xEF\xBB\xBF  ISO-10303-21;\n"), ContentKind::kStep);
  EXPECT_EQ(SniffBytes(" \n{\"a\": 1}"), ContentKind::kJson);
  EXPECT_EQ(SniffBytes("[1]"), ContentKind::kJson);
  EXPECT_EQ(SniffBytes("1.0 2.0 3.0\n"), ContentKind::kText);
  EXPECT_EQ(SniffBytes("Stra\xC3\x9F" "e;DN50;60,3\n"), ContentKind::kText);
  EXPECT_EQ(SniffBytes(std::string("\x01\x02\x00\x03", 4)), ContentKind::kBinary);
}

TEST(WrongKindError, NamesFileWhatItIsAndWhatWasExpected) {
  const Error e = WrongKindError("/data/blob", ContentKind::kZip, "a point cloud");
  EXPECT_EQ(e.code, ErrorCode::kInvalidData);
  EXPECT_EQ(e.message, "/data/blob: looks like a zip archive, not a point cloud");
}

TEST(SniffContent, MissingFileIsNotFound) {
  auto r = SniffContent("/nonexistent/dir/file");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
}

}  // namespace
}  // namespace asbuilt::inspect
