#include "core/io/ply/ply_body_reader.h"

#include <gtest/gtest.h>

#include "core/io/base/endian.h"
#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;

struct Opened {
  std::unique_ptr<FileReader> reader;
  PlyHeader header;
};

Opened Open(const TempDir& dir, const std::string& content) {
  WriteFile(dir.File("b.ply"), content);
  Opened o;
  o.reader = FileReader::Open(dir.File("b.ply")).value();
  auto h = ReadPlyHeader(*o.reader);
  EXPECT_TRUE(h.ok()) << h.error().message;
  o.header = std::move(h).value();
  return o;
}

std::string FaceData() {
  std::string d;
  uint8_t b[4];
  for (int n : {3, 0, 5}) {
    d.push_back(static_cast<char>(n));
    for (int k = 0; k < n; ++k) {
      StoreLE<int32_t>(b, k);
      d.append(reinterpret_cast<const char*>(b), 4);
    }
  }
  return d;
}

TEST(PlyBodyReader, SkipsAListElementToItsExactEnd) {
  TempDir dir;
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement face 3\nproperty list uchar int v\nend_header\n";
  Opened o = Open(dir, head + FaceData());
  PlyBodyReader body(*o.reader, o.header);
  ASSERT_TRUE(body.CheckDeclaredSize().ok());
  ASSERT_TRUE(body.SkipElement(o.header.elements[0]).ok());
  EXPECT_EQ(o.reader->offset(), head.size() + 3 + 8 * 4);
  EXPECT_TRUE(body.CheckEnd().ok());
}

TEST(PlyBodyReader, AsciiSkipChecksEveryRecord) {
  TempDir dir;
  Opened o = Open(dir, "ply\nformat ascii 1.0\nelement face 2\nproperty list uchar int v\nproperty float q\n"
                       "end_header\n3 0 1 2 0.5\n\n2 0 1\n");
  PlyBodyReader body(*o.reader, o.header);
  auto s = body.SkipElement(o.header.elements[0]);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("record 1"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("too few"), std::string::npos) << s.error().message;
}

TEST(PlyBodyReader, DeclaredSizeSumsAllElements) {
  TempDir dir;
  // Each element alone fits in the 16 bytes, both together do not.
  Opened o = Open(dir, "ply\nformat binary_little_endian 1.0\nelement a 2\nproperty int x\n"
                       "element b 3\nproperty int y\nend_header\n" + std::string(16, '\0'));
  PlyBodyReader body(*o.reader, o.header);
  auto s = body.CheckDeclaredSize();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("'b' records"), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace asbuilt::io
