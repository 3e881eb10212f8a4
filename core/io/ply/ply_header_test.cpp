#include "core/io/ply/ply_header.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace asbuilt::io {
namespace {

using asbuilt::testing::TempDir;
using asbuilt::testing::WriteFile;

Result<PlyHeader> ParseText(const TempDir& dir, const std::string& text) {
  const std::string path = dir.File("h.ply");
  WriteFile(path, text);
  auto reader = FileReader::Open(path);
  EXPECT_TRUE(reader.ok());
  return ReadPlyHeader(**reader);
}

TEST(PlyHeader, ParsesElementsListsCommentsAndDataOffset) {
  TempDir dir;
  const std::string text =
      "ply\nformat binary_big_endian 1.0\ncomment made by hand\ncomment crs EPSG:32633\n"
      "comment units mm\nobj_info scanner 7\nelement vertex 12\nproperty float32 x\n"
      "property   double  y\nproperty uchar z\nelement face 3\nproperty list uint8 int32 vertex_indices\n"
      "end_header\n";
  auto h = ParseText(dir, text + "DATA");
  ASSERT_TRUE(h.ok()) << h.error().message;
  EXPECT_EQ(h->encoding, PlyEncoding::kBinaryBigEndian);
  EXPECT_EQ(h->data_offset, text.size());
  EXPECT_EQ(h->comments, std::vector<std::string>{"made by hand"});
  EXPECT_EQ(h->obj_info, std::vector<std::string>{"scanner 7"});
  EXPECT_EQ(h->coordinate_system.crs, "EPSG:32633");
  EXPECT_EQ(h->coordinate_system.unit, LengthUnit::kMillimetre);
  ASSERT_EQ(h->elements.size(), 2u);
  const PlyElement& v = h->elements[0];
  EXPECT_EQ(v.count, 12u);
  EXPECT_EQ(v.MinBinaryRecordSize(), 4u + 8u + 1u);
  EXPECT_FALSE(v.has_lists());
  const PlyElement* f = h->Find("face");
  ASSERT_NE(f, nullptr);
  EXPECT_TRUE(f->has_lists());
  EXPECT_EQ(f->properties[0].count_type, ScalarType::kUInt8);
  EXPECT_EQ(f->properties[0].type, ScalarType::kInt32);
  EXPECT_EQ(f->MinBinaryRecordSize(), 1u);
  EXPECT_EQ(f->header_offset, text.find("element face"));
}

TEST(PlyHeader, FormatThenParseIsTheSame) {
  PlyHeader h;
  h.encoding = PlyEncoding::kAscii;
  h.comments = {"hello"};
  h.coordinate_system = {"EPSG:25833", LengthUnit::kFoot};
  h.obj_info = {"x"};
  PlyElement v;
  v.name = "vertex";
  v.count = 5;
  v.properties = {{"x", ScalarType::kFloat64, false, ScalarType::kUInt8},
                  {"n", ScalarType::kInt16, true, ScalarType::kUInt16}};
  h.elements.push_back(v);
  const std::string text = FormatPlyHeader(h);
  EXPECT_NE(text.find("property list ushort short n\n"), std::string::npos) << text;
  TempDir dir;
  auto back = ParseText(dir, text);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->encoding, PlyEncoding::kAscii);
  EXPECT_EQ(back->comments, h.comments);
  EXPECT_EQ(back->obj_info, h.obj_info);
  EXPECT_EQ(back->coordinate_system.crs, "EPSG:25833");
  EXPECT_EQ(back->coordinate_system.unit, LengthUnit::kFoot);
  ASSERT_EQ(back->elements.size(), 1u);
  EXPECT_EQ(back->elements[0].properties[1].is_list, true);
  EXPECT_EQ(back->elements[0].properties[1].count_type, ScalarType::kUInt16);
  EXPECT_EQ(back->data_offset, text.size());
}

TEST(PlyHeader, ErrorsNameTheLineOffset) {
  TempDir dir;
  const std::string text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty foo x\n";
  auto h = ParseText(dir, text);
  ASSERT_FALSE(h.ok());
  EXPECT_NE(h.error().message.find("byte " + std::to_string(text.find("property"))), std::string::npos)
      << h.error().message;
}

TEST(PlyHeader, TypeNamesAndUnits) {
  for (auto [name, type] : std::vector<std::pair<std::string, ScalarType>>{
           {"char", ScalarType::kInt8}, {"uint8", ScalarType::kUInt8}, {"short", ScalarType::kInt16},
           {"uint16", ScalarType::kUInt16}, {"int", ScalarType::kInt32}, {"uint32", ScalarType::kUInt32},
           {"float", ScalarType::kFloat32}, {"float64", ScalarType::kFloat64}}) {
    ASSERT_TRUE(ParsePlyType(name).has_value()) << name;
    EXPECT_EQ(*ParsePlyType(name), type) << name;
    EXPECT_EQ(*ParsePlyType(PlyTypeName(type)), type);
  }
  EXPECT_FALSE(ParsePlyType("int64").has_value());
  EXPECT_EQ(ParseLengthUnit("Meter"), LengthUnit::kMetre);
  EXPECT_EQ(ParseLengthUnit("us_survey_foot"), LengthUnit::kUsSurveyFoot);
  EXPECT_EQ(ParseLengthUnit("cubits"), LengthUnit::kUnknown);
}

}  // namespace
}  // namespace asbuilt::io
