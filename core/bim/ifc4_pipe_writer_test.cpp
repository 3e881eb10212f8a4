#include "core/bim/ifc4_pipe_writer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "core/bim/ifc_guid.h"
#include "core/bim/web_ifc_test_util.h"
#include "tests/support/test_support.h"

namespace asbuilt::bim {
namespace {

namespace fs = std::filesystem;
using asbuilt::testing::ReadFile;
using asbuilt::testing::TempDir;

const Eigen::Vector3d kOrigin(500000.0, 4000000.0, 100.0);

// prefix + number, by snprintf: GCC 12 at -O3 warns falsely (-Wrestrict,
// bug 105329) about "literal" + std::to_string(n).
std::string Numbered(const char* prefix, int n, const char* suffix = "") {
  char text[64];
  std::snprintf(text, sizeof text, "%s%d%s", prefix, n, suffix);
  return text;
}

std::vector<IfcPipe> RackPipes() {
  std::vector<IfcPipe> pipes(3);
  pipes[0].id = "P1";
  pipes[0].start = kOrigin + Eigen::Vector3d(12.3456789, 7.6543211, 3.25);
  pipes[0].direction = {1, 0, 0};
  pipes[0].radius = 0.057150;
  pipes[0].length = 8.5;
  pipes[0].nominal_diameter_m = 0.1016;
  pipes[0].outside_diameter_m = 0.1143;
  pipes[0].standard = "ASME B36.10M";
  pipes[0].nominal_size = "NPS 4";
  pipes[0].rms_m = 0.0011;
  pipes[0].max_deviation_m = 0.0042;
  pipes[0].inliers = 12345;
  pipes[1].id = "P2-vertical";
  pipes[1].start = kOrigin + Eigen::Vector3d(-3.000123, 45.987654, 0.5);
  pipes[1].direction = {0, 0, 1};
  pipes[1].radius = 0.3048;
  pipes[1].length = 4.125;
  pipes[2].id = "Rohr ä/3";  // non-ASCII survives
  pipes[2].start = kOrigin + Eigen::Vector3d(101.1, -0.00042, 6.75);
  pipes[2].direction = Eigen::Vector3d(0.6, 0.8, 0.05).normalized();
  pipes[2].radius = 0.0133350;
  pipes[2].length = 23.7;
  pipes[2].nominal_size = "DN25";
  return pipes;
}

// --- web-ifc (npm) as the independent reader --------------------------------

nlohmann::json ReadWithWebIfc(const std::string& ifc, const TempDir& dir) {
  return testing::RunWebIfcScript("read_ifc.js", ifc, dir);
}

Eigen::Vector3d Vec(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

void ExpectPipesMatch(const nlohmann::json& seen, const std::vector<IfcPipe>& pipes,
                      const Eigen::Vector3d& offset) {
  ASSERT_EQ(seen["counts"]["IfcPipeSegment"].get<size_t>(), pipes.size());
  ASSERT_EQ(seen["pipes"].size(), pipes.size());
  for (size_t i = 0; i < pipes.size(); ++i) {
    const nlohmann::json& p = seen["pipes"][i];
    const IfcPipe& truth = pipes[i];
    EXPECT_EQ(p["name"], truth.id);
    EXPECT_EQ(p["predefinedType"], "RIGIDSEGMENT");
    EXPECT_EQ(p["containedIn"], "As-built");
    EXPECT_EQ(p["representation"]["identifier"], "Body");
    EXPECT_EQ(p["representation"]["type"], "SweptSolid");
    EXPECT_EQ(p["profileType"], "AREA");
    // Placement chain composed from web-ifc's entities, plus the map offset.
    const Eigen::Vector3d start = Vec(p["start"]) + offset;
    EXPECT_LT((start - truth.start).norm(), 1e-6) << truth.id;   // far below 0.1 mm
    EXPECT_LT(Vec(p["axis"]).cross(truth.direction.normalized()).norm(), 1e-9) << truth.id;
    EXPECT_GT(Vec(p["axis"]).dot(truth.direction), 0) << truth.id;
    EXPECT_NEAR(p["depth"].get<double>(), truth.length, 1e-6 * truth.length) << truth.id;
    EXPECT_NEAR(p["radius"].get<double>(), truth.radius, 1e-6 * truth.radius) << truth.id;
    // web-ifc's own tessellation, placed by web-ifc: every vertex on the
    // cylinder (float32 vertex data: a few micrometres).
    const nlohmann::json& mesh = p["mesh"];
    EXPECT_GT(mesh["vertices"].get<int>(), 20) << truth.id;
    EXPECT_NEAR(mesh["minRadial"].get<double>(), truth.radius, 2e-5) << truth.id;
    EXPECT_NEAR(mesh["maxRadial"].get<double>(), truth.radius, 2e-5) << truth.id;
    EXPECT_NEAR(mesh["minAxial"].get<double>(), 0.0, 2e-5) << truth.id;
    EXPECT_NEAR(mesh["maxAxial"].get<double>(), truth.length, 2e-5) << truth.id;
  }
}

TEST(Ifc4PipeWriter, WebIfcReadsGeoreferencedPipesViaMapConversion) {
  REQUIRE_WEB_IFC();
  TempDir dir;
  const std::string path = dir.File("pipes.ifc");
  const auto pipes = RackPipes();
  IfcProjectInfo info;
  info.origin = kOrigin;
  info.crs = "EPSG:32633";
  ASSERT_TRUE(WriteIfc4Pipes(path, pipes, info).ok());

  const nlohmann::json seen = ReadWithWebIfc(path, dir);
  ASSERT_FALSE(seen.is_null());
  EXPECT_EQ(seen["schema"], "IFC4");
  EXPECT_EQ(seen["counts"]["IfcProject"], 1);
  EXPECT_EQ(seen["counts"]["IfcSite"], 1);
  EXPECT_EQ(seen["counts"]["IfcBuilding"], 1);
  EXPECT_EQ(seen["counts"]["IfcBuildingStorey"], 1);
  EXPECT_EQ(seen["counts"]["IfcRelAggregates"], 3);
  EXPECT_EQ(seen["counts"]["IfcRelContainedInSpatialStructure"], 1);
  ASSERT_EQ(seen["counts"]["IfcMapConversion"], 1);
  EXPECT_EQ(seen["mapConversion"]["crs"], "EPSG:32633");
  EXPECT_EQ(seen["mapConversion"]["eastings"].get<double>(), kOrigin.x());
  EXPECT_EQ(seen["mapConversion"]["northings"].get<double>(), kOrigin.y());
  EXPECT_EQ(seen["mapConversion"]["height"].get<double>(), kOrigin.z());
  bool metre = false;
  for (const auto& u : seen["units"])
    if (u["type"] == "LENGTHUNIT") metre = u["name"] == "METRE" && u["prefix"].is_null();
  EXPECT_TRUE(metre) << seen["units"].dump();

  ExpectPipesMatch(seen, pipes, kOrigin);

  const nlohmann::json& fit = seen["pipes"][0]["psets"]["Pset_AsBuiltFit"];
  EXPECT_DOUBLE_EQ(fit["FittedRadius"].get<double>(), 0.05715);
  EXPECT_DOUBLE_EQ(fit["Rms"].get<double>(), 0.0011);
  EXPECT_DOUBLE_EQ(fit["MaxDeviation"].get<double>(), 0.0042);
  EXPECT_EQ(fit["Inliers"], 12345);
  EXPECT_EQ(fit["Standard"], "ASME B36.10M");
  EXPECT_EQ(fit["NominalSize"], "NPS 4");
  const nlohmann::json& common = seen["pipes"][0]["psets"]["Pset_PipeSegmentTypeCommon"];
  EXPECT_DOUBLE_EQ(common["NominalDiameter"].get<double>(), 0.1016);
  EXPECT_DOUBLE_EQ(common["OuterDiameter"].get<double>(), 0.1143);
  // Unsnapped pipe: no common pset, the fit pset still there.
  EXPECT_FALSE(seen["pipes"][1]["psets"].contains("Pset_PipeSegmentTypeCommon"));
  EXPECT_TRUE(seen["pipes"][1]["psets"].contains("Pset_AsBuiltFit"));

  std::set<std::string> guids;
  for (const auto& g : seen["globalIds"]) {
    EXPECT_TRUE(DecodeIfcGuid(g.get<std::string>()).has_value()) << g;
    EXPECT_TRUE(guids.insert(g.get<std::string>()).second) << "duplicate " << g;
  }
  EXPECT_EQ(guids.size(), 4u + 3u + 3u + 1u + 2u * 4u);  // spatial, pipes, aggregates, contained, pset+rel
}

TEST(Ifc4PipeWriter, WebIfcReadsSiteOffsetWithoutCrs) {
  REQUIRE_WEB_IFC();
  TempDir dir;
  const std::string path = dir.File("pipes.ifc");
  const auto pipes = RackPipes();
  IfcProjectInfo info;
  info.origin = kOrigin;  // no CRS: the site placement carries it
  ASSERT_TRUE(WriteIfc4Pipes(path, pipes, info).ok());
  const nlohmann::json seen = ReadWithWebIfc(path, dir);
  ASSERT_FALSE(seen.is_null());
  EXPECT_EQ(seen["counts"]["IfcMapConversion"], 0);
  ExpectPipesMatch(seen, pipes, Eigen::Vector3d::Zero());
}

TEST(Ifc4PipeWriter, WebIfcReadsManyPipes) {
  REQUIRE_WEB_IFC();
  TempDir dir;
  std::vector<IfcPipe> pipes;
  for (int i = 0; i < 500; ++i) {
    IfcPipe p;
    p.id = Numbered("P", 1000 + i);
    const double a = 0.013 * i;
    p.start = kOrigin + Eigen::Vector3d(0.37 * i, -0.21 * i, 0.01 * i);
    p.direction = Eigen::Vector3d(std::cos(a), std::sin(a), 0.2 * std::sin(3 * a)).normalized();
    p.radius = 0.01 + 0.001 * i;
    p.length = 0.5 + 0.05 * i;
    pipes.push_back(p);
  }
  IfcProjectInfo info;
  info.origin = kOrigin;
  info.crs = "EPSG:25832";
  const std::string path = dir.File("many.ifc");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(WriteIfc4Pipes(path, pipes, info).ok());
  const auto t1 = std::chrono::steady_clock::now();
  const nlohmann::json seen = ReadWithWebIfc(path, dir);
  const auto t2 = std::chrono::steady_clock::now();
  ASSERT_FALSE(seen.is_null());
  ExpectPipesMatch(seen, pipes, kOrigin);
  using ms = std::chrono::duration<double, std::milli>;
  RecordProperty("write_ms", std::to_string(ms(t1 - t0).count()));
  RecordProperty("node_web_ifc_read_ms", std::to_string(ms(t2 - t1).count()));
  RecordProperty("bytes", std::to_string(fs::file_size(path)));
}

// --- the file itself ----------------------------------------------------------

TEST(Ifc4PipeWriter, SameInputGivesTheSameBytes) {
  const auto pipes = RackPipes();
  IfcProjectInfo info;
  info.origin = kOrigin;
  info.crs = "EPSG:32633";
  info.guid_key = "dataset-42/job-7";
  auto a = Ifc4PipesText(pipes, info);
  auto b = Ifc4PipesText(pipes, info);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a, *b);
  info.guid_key = "dataset-42/job-8";
  auto c = Ifc4PipesText(pipes, info);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(*a, *c);  // other key, other GlobalIds
}

TEST(Ifc4PipeWriter, TextIsWellFormedStep21) {
  const auto pipes = RackPipes();
  IfcProjectInfo info;
  info.origin = kOrigin;
  auto text = Ifc4PipesText(pipes, info);
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(text->rfind("ISO-10303-21;\nHEADER;\n", 0), 0u);
  EXPECT_NE(text->find("FILE_SCHEMA(('IFC4'));"), std::string::npos);
  EXPECT_NE(text->find("'Rohr \\X2\\00E4\\X0\\/3'"), std::string::npos);
  EXPECT_NE(text->find("IFCSIUNIT(*,.LENGTHUNIT.,$,.METRE.)"), std::string::npos);
  // Exact offset in the site placement: 500000., 4000000., 100.
  EXPECT_NE(text->find("IFCCARTESIANPOINT((500000.,4000000.,100.))"), std::string::npos);
  EXPECT_EQ(text->substr(text->size() - 18), "END-ISO-10303-21;\n");
  // Every line of DATA is "#n=ENTITY(...);" with n counting up from 1.
  const size_t data = text->find("DATA;\n") + 6;
  const size_t end = text->find("ENDSEC;\n", data);
  int expected = 1;
  for (size_t at = data; at < end;) {
    const size_t nl = text->find('\n', at);
    const std::string line = text->substr(at, nl - at);
    ASSERT_EQ(line.rfind(Numbered("#", expected, "=IFC"), 0), 0u) << line;
    ASSERT_EQ(line.substr(line.size() - 2), ");") << line;
    at = nl + 1;
    ++expected;
  }
}

TEST(Ifc4PipeWriter, RefusesBadPipesNamingThem) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case { std::string field; void (*spoil)(IfcPipe&); };
  const std::vector<Case> cases = {
      {"radius", [](IfcPipe& p) { p.radius = std::numeric_limits<double>::quiet_NaN(); }},
      {"radius", [](IfcPipe& p) { p.radius = 0; }},
      {"length", [](IfcPipe& p) { p.length = -1; }},
      {"length", [](IfcPipe& p) { p.length = std::numeric_limits<double>::infinity(); }},
      {"direction", [](IfcPipe& p) { p.direction = Eigen::Vector3d::Zero(); }},
      {"start", [](IfcPipe& p) { p.start.x() = std::numeric_limits<double>::quiet_NaN(); }},
      {"UTF-8", [](IfcPipe& p) { p.standard = "bad\xff"; }},
  };
  (void)nan;
  for (const Case& c : cases) {
    auto pipes = RackPipes();
    c.spoil(pipes[1]);
    auto r = Ifc4PipesText(pipes);
    ASSERT_FALSE(r.ok()) << c.field;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(r.error().message.find("'P2-vertical'"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(c.field), std::string::npos) << r.error().message;
  }
  auto dup = RackPipes();
  dup[2].id = "P1";
  auto r = Ifc4PipesText(dup);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("twice"), std::string::npos);
  auto empty_id = RackPipes();
  empty_id[0].id.clear();
  EXPECT_FALSE(Ifc4PipesText(empty_id).ok());
  IfcProjectInfo bad_origin;
  bad_origin.origin.y() = nan;
  EXPECT_FALSE(Ifc4PipesText(RackPipes(), bad_origin).ok());
}

TEST(Ifc4PipeWriter, RefusesEmptyListAndUnwritablePath) {
  TempDir dir;
  const Status empty = WriteIfc4Pipes(dir.File("x.ifc"), {});
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(fs::exists(dir.File("x.ifc")));

  const std::string path = dir.File("missing-folder/pipes.ifc");
  const Status s = WriteIfc4Pipes(path, RackPipes());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kIoError);
  EXPECT_NE(s.error().message.find(path), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace asbuilt::bim
