#include "core/io/pcd/pcd_body_reader.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;

const std::string kHeader =
    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";

Status ReadBody(const TempDir& dir, const std::string& tail, PointCloud& cloud) {
  std::string data(24, '\0');
  const float xyz[6] = {1, 2, 3, 4, 5, 6};
  std::memcpy(data.data(), xyz, sizeof(xyz));
  WriteFile(dir.File("b.pcd"), kHeader + data + tail);
  auto reader = FileReader::Open(dir.File("b.pcd")).value();
  auto header = ReadPcdHeader(*reader);
  EXPECT_TRUE(header.ok());
  auto layout = MakePcdLayout(*header, *reader);
  EXPECT_TRUE(layout.ok());
  std::vector<DecodedField> fields;
  for (const auto& s : layout->slots) fields.push_back(s.field);
  PointRecordDecoder decoder(cloud, fields, {}, *reader);
  PcdBodyReader body(*reader, *header, *layout, decoder);
  if (Status s = body.CheckDeclaredSize(); !s.ok()) return s;
  if (Status s = body.Read(); !s.ok()) return s;
  return body.CheckEnd();
}

TEST(PcdBodyReader, ZeroPaddingAcceptedOtherTailsNot) {
  TempDir dir;
  PointCloud a;
  ASSERT_TRUE(ReadBody(dir, std::string(5000, '\0'), a).ok());
  EXPECT_EQ(a.positions()[1], Eigen::Vector3f(4, 5, 6));
  PointCloud b;
  auto s = ReadBody(dir, std::string(10, '\0') + "\x01", b);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("byte " + std::to_string(kHeader.size() + 24)), std::string::npos)
      << s.error().message;
  PointCloud c;
  EXPECT_FALSE(ReadBody(dir, std::string(size_t{1} << 17, '\0'), c).ok());  // too much to be padding
}

}  // namespace
}  // namespace asbuilt::io
