#include "core/io/text/text_columns.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace asbuilt::io::text {
namespace {

std::vector<ColumnRole> Roles(const std::vector<Column>& c) {
  std::vector<ColumnRole> r;
  for (const auto& x : c) r.push_back(x.role);
  return r;
}

TEST(TextColumns, NamesAndAliasesResolveCaseInsensitively) {
  EXPECT_EQ(ResolveColumnName("X").role, ColumnRole::kX);
  EXPECT_EQ(ResolveColumnName("\"Y\"").role, ColumnRole::kY);
  EXPECT_EQ(ResolveColumnName("//X").role, ColumnRole::kX);
  EXPECT_EQ(ResolveColumnName("Easting").role, ColumnRole::kX);
  EXPECT_EQ(ResolveColumnName("Nx").role, ColumnRole::kNx);
  EXPECT_EQ(ResolveColumnName("Normal_Z").role, ColumnRole::kNz);
  EXPECT_EQ(ResolveColumnName("Red").role, ColumnRole::kR);
  EXPECT_EQ(ResolveColumnName("intensity").role, ColumnRole::kIntensity);
  EXPECT_EQ(ResolveColumnName("Classification").role, ColumnRole::kLabel);
  EXPECT_EQ(ResolveColumnName("_").role, ColumnRole::kSkip);
  const Column sf = ResolveColumnName("Scalar field");
  EXPECT_EQ(sf.role, ColumnRole::kExtra);
  EXPECT_EQ(sf.name, "Scalar field");
  EXPECT_EQ(ResolveColumnName("Intensity").name, "intensity");
}

TEST(TextColumns, ParsesListsSeparatedByCommasOrBlanks) {
  EXPECT_EQ(Roles(ParseColumnList("x,y,z,_,nx,ny,nz")),
            (std::vector<ColumnRole>{ColumnRole::kX, ColumnRole::kY, ColumnRole::kZ,
                                     ColumnRole::kSkip, ColumnRole::kNx, ColumnRole::kNy,
                                     ColumnRole::kNz}));
  EXPECT_EQ(ParseColumnList("x y z intensity").size(), 4u);
  EXPECT_EQ(ParseColumnList("x,y,z,,i").size(), 5u);  // an empty name skips
  EXPECT_EQ(ParseColumnList("x,y,z,,i")[3].role, ColumnRole::kSkip);
}

TEST(TextColumns, ChecksTheMapping) {
  EXPECT_TRUE(CheckColumns(ParseColumnList("x,y,z,dev"), "m").ok());
  auto s = CheckColumns(ParseColumnList("x,y,i"), "the header line");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(s.error().message, ::testing::HasSubstr("the header line must name column z"));
  EXPECT_FALSE(CheckColumns(ParseColumnList("x,y,z,x"), "m").ok());
  EXPECT_FALSE(CheckColumns(ParseColumnList("x,y,z,i,intensity"), "m").ok());
  EXPECT_FALSE(CheckColumns(ParseColumnList("x,y,z,nx,ny"), "m").ok());
  EXPECT_FALSE(CheckColumns(ParseColumnList("x,y,z,r"), "m").ok());
  EXPECT_FALSE(CheckColumns(ParseColumnList("x,y,z,dev,dev"), "m").ok());
}

TEST(TextColumns, DefaultsByCount) {
  EXPECT_EQ(DefaultColumns(3)->size(), 3u);
  EXPECT_EQ((*DefaultColumns(4))[3].role, ColumnRole::kIntensity);
  EXPECT_EQ((*DefaultColumns(6))[3].role, ColumnRole::kR);
  EXPECT_EQ((*DefaultColumns(7))[3].role, ColumnRole::kIntensity);
  EXPECT_EQ((*DefaultColumns(7))[4].role, ColumnRole::kR);
  EXPECT_EQ((*DefaultColumns(9))[6].role, ColumnRole::kNx);
  EXPECT_FALSE(DefaultColumns(5).has_value());
  EXPECT_FALSE(DefaultColumns(2).has_value());
  EXPECT_FALSE(DefaultColumns(8).has_value());
}

}  // namespace
}  // namespace asbuilt::io::text
