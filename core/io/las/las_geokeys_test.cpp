#include "core/io/las/las_geokeys.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/io/base/endian.h"

namespace asbuilt::io::las {
namespace {

std::vector<uint8_t> Words(std::initializer_list<uint16_t> words) {
  std::vector<uint8_t> out(words.size() * 2);
  size_t i = 0;
  for (uint16_t w : words) StoreLE<uint16_t>(out.data() + 2 * i++, w);
  return out;
}

TEST(LasGeoKeys, ParsesAProjectedDirectory) {
  std::vector<std::string> w;
  const auto info = ParseGeoKeyDirectory(
      Words({1, 1, 0, 4, 1024, 0, 1, 1, 1025, 0, 1, 1, 3072, 0, 1, 32633, 3076, 0, 1, 9001}), w);
  EXPECT_EQ(info.projected_epsg, 32633);
  EXPECT_EQ(info.geographic_epsg, 0);
  EXPECT_EQ(info.linear_units, 9001);
  EXPECT_TRUE(w.empty());
}

TEST(LasGeoKeys, UserDefinedAndIndirectKeysGiveNoCode) {
  std::vector<std::string> w;
  const auto info = ParseGeoKeyDirectory(
      Words({1, 1, 0, 2, 3072, 0, 1, 32767, 2048, 34736, 1, 0}), w);
  EXPECT_EQ(info.projected_epsg, 0);
  EXPECT_EQ(info.geographic_epsg, 0);
}

TEST(LasGeoKeys, ShortDirectoriesWarnAndReadWhatIsThere) {
  std::vector<std::string> w;
  auto info = ParseGeoKeyDirectory(Words({1, 1, 0, 9, 3072, 0, 1, 2056}), w);
  EXPECT_EQ(info.projected_epsg, 2056);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], ::testing::HasSubstr("declares 9 keys"));
  w.clear();
  info = ParseGeoKeyDirectory(Words({1, 1}), w);
  EXPECT_EQ(info.projected_epsg, 0);
  EXPECT_EQ(w.size(), 1u);
}

TEST(LasGeoKeys, BuildThenParseRoundTrips) {
  std::vector<std::string> w;
  auto info = ParseGeoKeyDirectory(BuildGeoKeyDirectory(32633, LengthUnit::kMetre), w);
  EXPECT_EQ(info.projected_epsg, 32633);
  EXPECT_EQ(info.linear_units, 9001);
  info = ParseGeoKeyDirectory(BuildGeoKeyDirectory(2263, LengthUnit::kUsSurveyFoot), w);
  EXPECT_EQ(info.projected_epsg, 2263);
  EXPECT_EQ(info.linear_units, 9003);
  info = ParseGeoKeyDirectory(BuildGeoKeyDirectory(4326, LengthUnit::kUnknown), w);
  EXPECT_EQ(info.geographic_epsg, 4326);
  EXPECT_EQ(info.projected_epsg, 0);
  EXPECT_TRUE(w.empty());
  // Keys are sorted by id, as GeoTIFF requires.
  const auto bytes = BuildGeoKeyDirectory(25832, LengthUnit::kMetre);
  uint16_t last = 0;
  for (size_t k = 0; k < LoadLE<uint16_t>(bytes.data() + 6); ++k) {
    const uint16_t id = LoadLE<uint16_t>(bytes.data() + 8 + 8 * k);
    EXPECT_GT(id, last);
    last = id;
  }
}

TEST(LasGeoKeys, EpsgRuleAndUnitCodes) {
  EXPECT_TRUE(IsGeographicEpsg(4326));
  EXPECT_TRUE(IsGeographicEpsg(4258));
  EXPECT_FALSE(IsGeographicEpsg(32633));
  EXPECT_FALSE(IsGeographicEpsg(2056));
  EXPECT_FALSE(IsGeographicEpsg(25832));
  EXPECT_EQ(UnitFromEpsgCode(9002), LengthUnit::kFoot);
  EXPECT_EQ(UnitFromEpsgCode(1025), LengthUnit::kMillimetre);
  EXPECT_EQ(UnitFromEpsgCode(9999), LengthUnit::kUnknown);
  EXPECT_EQ(EpsgCodeFromUnit(LengthUnit::kUsSurveyFoot), 9003);
  EXPECT_EQ(EpsgCodeFromUnit(LengthUnit::kUnknown), 0);
}

}  // namespace
}  // namespace asbuilt::io::las
