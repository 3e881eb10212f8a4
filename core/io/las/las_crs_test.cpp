#include "core/io/las/las_crs.h"

#include <gtest/gtest.h>

#include "core/io/las/las_geokeys.h"

namespace asbuilt::io::las {
namespace {

LasVlr Make(std::string_view user, uint16_t record, const std::string& text) {
  LasVlr v;
  v.user_id = std::string(user);
  v.record_id = record;
  v.payload.assign(text.begin(), text.end());
  return v;
}

TEST(LasCrs, ParseEpsgAcceptsOnlyWholeCodes) {
  EXPECT_EQ(ParseEpsg("EPSG:32633"), 32633);
  EXPECT_EQ(ParseEpsg(" epsg:2056 "), 2056);
  EXPECT_FALSE(ParseEpsg("EPSG:"));
  EXPECT_FALSE(ParseEpsg("EPSG:12a"));
  EXPECT_FALSE(ParseEpsg("EPSG:-5"));
  EXPECT_FALSE(ParseEpsg("ENU:1,2,3"));
}

TEST(LasCrs, WktDetectionAndUnits) {
  EXPECT_TRUE(LooksLikeWkt("PROJCS[\"x\"]"));
  EXPECT_TRUE(LooksLikeWkt("  PROJCRS[\"x\"]"));
  EXPECT_TRUE(LooksLikeWkt("COMPD_CS[\"x\"]"));
  EXPECT_FALSE(LooksLikeWkt("EPSG:4326"));
  EXPECT_FALSE(LooksLikeWkt("ENU:52,13,0"));
  EXPECT_FALSE(LooksLikeWkt(""));
  EXPECT_EQ(UnitFromWkt("PROJCS[\"a\",GEOGCS[\"b\",UNIT[\"degree\",0.01]],UNIT[\"metre\",1]]"),
            LengthUnit::kMetre);
  EXPECT_EQ(UnitFromWkt("PROJCS[\"a\",UNIT[\"US survey foot\",0.3048006096]]"),
            LengthUnit::kUsSurveyFoot);
  EXPECT_EQ(UnitFromWkt("PROJCS[\"a\",UNIT[\"foot\",0.3048]]"), LengthUnit::kFoot);
  EXPECT_EQ(UnitFromWkt("PROJCRS[\"a\",CS[Cartesian,2],LENGTHUNIT[\"metre\",1]]"),
            LengthUnit::kMetre);
  EXPECT_EQ(UnitFromWkt("GEOGCS[\"WGS 84\",UNIT[\"degree\",0.01]]"), LengthUnit::kUnknown);
  EXPECT_EQ(UnitFromWkt("PROJCS[\"a\",UNIT[\"furlong\",201]]"), LengthUnit::kUnknown);
}

TEST(LasCrs, WktWinsOverGeoKeysOnlyWithTheLas14Bit) {
  std::vector<std::string> w;
  const std::vector<LasVlr> vlrs = {
      Make(kProjectionUserId, kWktRecord, std::string("PROJCS[\"wkt\",UNIT[\"metre\",1]]") + '\0'),
      [] {
        LasVlr v;
        v.user_id = std::string(kProjectionUserId);
        v.record_id = kGeoKeyDirectoryRecord;
        v.payload = BuildGeoKeyDirectory(32633, LengthUnit::kMetre);
        return v;
      }()};
  LasHeader h;
  h.version_minor = 4;
  h.global_encoding = kWktBit;
  EXPECT_EQ(CrsFromVlrs(vlrs, h, w).crs, "PROJCS[\"wkt\",UNIT[\"metre\",1]]");
  h.global_encoding = 0;
  EXPECT_EQ(CrsFromVlrs(vlrs, h, w).crs, "EPSG:32633");
  h.version_minor = 2;
  h.global_encoding = kWktBit;  // the bit means nothing before 1.4
  EXPECT_EQ(CrsFromVlrs(vlrs, h, w).crs, "EPSG:32633");
  EXPECT_EQ(CrsFromVlrs(std::vector<LasVlr>{vlrs[0]}, h, w).crs,
            "PROJCS[\"wkt\",UNIT[\"metre\",1]]");
  EXPECT_EQ(CrsFromVlrs(std::vector<LasVlr>{}, h, w).crs, "");
}

TEST(LasCrs, BuildsOneRecordPerKindOfFrame) {
  auto epsg = BuildCrsVlrs({"EPSG:25832", LengthUnit::kMetre});
  ASSERT_TRUE(epsg.ok());
  EXPECT_EQ(epsg->vlr_count, 1u);
  EXPECT_FALSE(epsg->is_wkt);
  auto wkt = BuildCrsVlrs({"PROJCS[\"x\"]", LengthUnit::kMetre});
  ASSERT_TRUE(wkt.ok());
  EXPECT_TRUE(wkt->is_wkt);
  auto local = BuildCrsVlrs({"", LengthUnit::kMetre});
  ASSERT_TRUE(local.ok());
  EXPECT_EQ(local->vlr_count, 0u);
  auto too_big = BuildCrsVlrs({"EPSG:102100", LengthUnit::kMetre});
  ASSERT_FALSE(too_big.ok());
  EXPECT_EQ(too_big.error().code, ErrorCode::kInvalidArgument);
  auto long_wkt = BuildCrsVlrs({"PROJCS[" + std::string(70000, 'x') + "]", LengthUnit::kMetre});
  ASSERT_FALSE(long_wkt.ok());
  EXPECT_EQ(long_wkt.error().code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace asbuilt::io::las
