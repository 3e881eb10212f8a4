#include "core/fitting/pipe_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace asbuilt {
namespace {

using Eigen::Vector3d;
using nlohmann::json;

const Vector3d kOrigin(500000.0, 4000000.0, 100.0);

PipeReportEntry FittedPipe() {
  PipeReportEntry e;
  e.id = "P7";
  e.picks = {Vector3d(500001.25, 4000002.5, 103.1), Vector3d(500002.0, 4000002.5, 103.1)};
  e.verdict = FitVerdict::Pipe();
  e.cylinder = Cylinder{Vector3d(1.2345, 2.5, 3.0), Vector3d(2.0, 0.0, 0.0), 0.05705};
  e.segments = {{{*e.cylinder, -1.0, 1.0}, 4000}, {{*e.cylinder, 1.5, 2.0}, 800}};
  e.snap = SnapToCatalog(0.05705).value();
  e.rms_m = 0.0014;
  e.max_deviation_m = 0.0042;
  e.inliers = 4800;
  return e;
}

TEST(PipeReport, EntryIsGlobalAndCarriesEveryField) {
  auto text = PipeEntryJson(FittedPipe(), kOrigin);
  ASSERT_TRUE(text.ok()) << text.error().ToString();
  const json j = json::parse(*text);
  EXPECT_EQ(j["id"], "P7");
  EXPECT_EQ(j["verdict"], "pipe");
  ASSERT_EQ(j["picks"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["picks"][0][0].get<double>(), 500001.25);
  // Global = origin + local, to well under a millimetre at x = 500000.
  EXPECT_NEAR(j["start"][0].get<double>(), 500000.2345, 1e-9);
  EXPECT_NEAR(j["start"][1].get<double>(), 4000002.5, 1e-9);
  EXPECT_NEAR(j["start"][2].get<double>(), 103.0, 1e-9);
  EXPECT_NEAR(j["end"][0].get<double>(), 500003.2345, 1e-9);
  EXPECT_EQ(j["direction"], json::array({1.0, 0.0, 0.0}));  // normalised
  EXPECT_DOUBLE_EQ(j["radius"].get<double>(), 0.05705);
  EXPECT_DOUBLE_EQ(j["length"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["rms"].get<double>(), 0.0014);
  EXPECT_DOUBLE_EQ(j["max_deviation"].get<double>(), 0.0042);
  EXPECT_EQ(j["inliers"], 4800);
  ASSERT_EQ(j["segments"].size(), 2u);
  EXPECT_NEAR(j["segments"][1]["start"][0].get<double>(), 500002.7345, 1e-9);
  EXPECT_DOUBLE_EQ(j["segments"][1]["length"].get<double>(), 0.5);
  EXPECT_EQ(j["segments"][0]["inliers"], 4000);
  const json& n = j["nominal"];
  EXPECT_EQ(n["size"], "NPS 4");
  EXPECT_DOUBLE_EQ(n["od"].get<double>(), 0.1143);
  EXPECT_EQ(n["standard"], "ASME B36.10M");
  EXPECT_NEAR(n["difference"].get<double>(), -0.0002, 1e-12);
  EXPECT_EQ(n["site_catalog"], false);
  EXPECT_TRUE(n["alternatives"].is_array());
}

TEST(PipeReport, UnsnappedAndRefusedPipesUseNull) {
  PipeReportEntry unsnapped = FittedPipe();
  unsnapped.snap = SnapToCatalog(0.2).value();  // 400 mm: no size within 5 mm
  json j = json::parse(PipeEntryJson(unsnapped, kOrigin).value());
  EXPECT_TRUE(j["nominal"].is_null());
  EXPECT_DOUBLE_EQ(j["radius"].get<double>(), 0.05705);

  PipeReportEntry refused;
  refused.id = "W1";
  refused.picks = {Vector3d(500010.0, 4000001.0, 101.0)};
  refused.verdict = FitVerdict::Refused("planar");
  j = json::parse(PipeEntryJson(refused, kOrigin).value());
  EXPECT_EQ(j["verdict"], "refused: planar");
  for (const char* key : {"start", "end", "direction", "radius", "nominal", "length", "rms", "max_deviation"}) {
    EXPECT_TRUE(j[key].is_null()) << key;
  }
  EXPECT_EQ(j["inliers"], 0);
  EXPECT_TRUE(j["segments"].empty());

  PipeReportEntry flagged = FittedPipe();
  flagged.verdict = FitVerdict::Flagged("unstable curvature");
  j = json::parse(PipeEntryJson(flagged, kOrigin).value());
  EXPECT_EQ(j["verdict"], "flagged: unstable curvature");
  EXPECT_FALSE(j["start"].is_null());
}

TEST(PipeReport, WholeReportHasUnitsAndOneEntryPerPipe) {
  PipeReportEntry refused;
  refused.id = "W1";
  refused.verdict = FitVerdict::Refused("planar");
  const PipeReportEntry entries[] = {FittedPipe(), refused};
  auto text = PipeReportJson(entries, kOrigin);
  ASSERT_TRUE(text.ok());
  const json j = json::parse(*text);
  EXPECT_EQ(j["units"], "m");
  ASSERT_EQ(j["pipes"].size(), 2u);
  EXPECT_EQ(j["pipes"][0]["id"], "P7");
  EXPECT_EQ(j["pipes"][1]["id"], "W1");
  EXPECT_EQ(json::parse(PipeReportJson({}, kOrigin).value())["pipes"].size(), 0u);
}

TEST(PipeReport, BadEntriesAreInvalidArgumentNamingTheField) {
  auto expect_field = [](const PipeReportEntry& e, const Vector3d& origin, const std::string& field) {
    auto r = PipeEntryJson(e, origin);
    ASSERT_FALSE(r.ok()) << field;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
    const PipeReportEntry list[] = {e};
    EXPECT_FALSE(PipeReportJson(list, origin).ok());
  };
  PipeReportEntry e = FittedPipe();
  e.id.clear();
  expect_field(e, kOrigin, "id");
  expect_field(FittedPipe(), Vector3d(NAN, 0, 0), "origin");
  e = FittedPipe();
  e.picks[1].z() = INFINITY;
  expect_field(e, kOrigin, "picks");
  e = FittedPipe();
  e.segments.clear();
  expect_field(e, kOrigin, "segments");
  e = FittedPipe();
  e.segments[0].segment.end = -5.0;
  expect_field(e, kOrigin, "segments");
  e = FittedPipe();
  e.cylinder->radius = NAN;
  expect_field(e, kOrigin, "cylinder");
  e = FittedPipe();
  e.rms_m = NAN;
  expect_field(e, kOrigin, "rms");
}

}  // namespace
}  // namespace asbuilt
