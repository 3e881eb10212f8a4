#include "core/catalog/catalog_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/support/test_support.h"

namespace asbuilt::catalog {
namespace {

using ::asbuilt::testing::TempDir;
using ::asbuilt::testing::WriteFile;

void ExpectError(const Result<CatalogFile>& r, std::initializer_list<std::string_view> parts) {
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidData) << r.error().message;
  for (const std::string_view part : parts) {
    EXPECT_NE(r.error().message.find(part), std::string::npos) << "'" << part << "' not in: " << r.error().message;
  }
}

TEST(ParsePipeCatalogCsv, ReadsSizesMergesSchedulesAndKeepsWalls) {
  const std::string csv =
      "# site catalog, copper and steel\n"
      "standard,nominal,outside_diameter_mm,wall_thickness_mm,schedule\n"
      "ASME B36.10M,NPS 6,168.3,7.11,SCH 40\n"
      "ASME B36.10M,NPS 6,168.3,10.97,SCH 80\n"
      "\n"
      "ASME B36.10M,\"NPS 1 1/4\",42.2,3.56,SCH 40\n"
      "EN 1057,22x1,22.0,1.0,\n"
      "EN 10220,DN150,168.3,,\n";
  auto r = ParsePipeCatalogCsv(csv, "site.csv");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  const PipeCatalog& c = r->catalog;
  ASSERT_EQ(c.size(), 4u);  // the two NPS 6 schedules are one size
  EXPECT_NEAR(c.sizes()[0].outside_diameter_m, 0.022, 1e-12);  // ascending OD
  const PipeSize* nps6 = c.FindNominal("NPS 6", "ASME B36.10M");
  ASSERT_NE(nps6, nullptr);
  EXPECT_NEAR(nps6->outside_diameter_m, 0.1683, 1e-12);
  EXPECT_NEAR(nps6->nominal_size_m, 6 * 0.0254, 1e-12);
  const PipeSize* nps114 = c.FindNominal("NPS 1-1/4");
  ASSERT_NE(nps114, nullptr);
  EXPECT_NEAR(nps114->nominal_size_m, 1.25 * 0.0254, 1e-12);
  EXPECT_NEAR(c.FindNominal("DN150")->nominal_size_m, 0.150, 1e-12);
  EXPECT_EQ(c.FindNominal("22x1")->nominal_size_m, 0.0);  // no NPS/DN name, no column: unknown
  ASSERT_EQ(r->walls.size(), 4u);
  EXPECT_EQ(r->walls[1].schedule, "SCH 80");
  EXPECT_NEAR(r->walls[1].wall_thickness_m, 0.01097, 1e-12);
  EXPECT_EQ(r->walls[3].schedule, "");
}

TEST(ParsePipeCatalogCsv, SemicolonsWithDecimalCommaAndColumnsInAnyOrder) {
  const std::string csv =
      "Outside_Diameter_mm;Nominal;Standard;notes;nominal_size_mm\r\n"
      "168,3;DN150;Werksnorm A;Stahl;150\r\n"
      "  60,3 ; DN50 ; Werksnorm A ; ; \r\n";
  auto r = ParsePipeCatalogCsv(csv, "werk.csv");
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_EQ(r->catalog.size(), 2u);
  EXPECT_NEAR(r->catalog.sizes()[0].outside_diameter_m, 0.0603, 1e-12);
  EXPECT_NEAR(r->catalog.sizes()[1].nominal_size_m, 0.150, 1e-12);
  EXPECT_EQ(r->catalog.sizes()[1].standard, "Werksnorm A");
}

TEST(ParsePipeCatalogCsv, ErrorsNameFileLineAndField) {
  const std::string header = "standard,nominal,outside_diameter_mm,wall_thickness_mm\n";
  ExpectError(ParsePipeCatalogCsv(header + "A,DN50,abc,2\n", "c.csv"),
              {"c.csv: line 2", "outside_diameter_mm", "abc"});
  ExpectError(ParsePipeCatalogCsv(header + "A,DN50,60.3,2\nA,DN65,0,2\n", "c.csv"),
              {"c.csv: line 3", "outside_diameter_mm"});
  ExpectError(ParsePipeCatalogCsv(header + "A,DN50,-60.3,2\n", "c.csv"), {"line 2", "outside_diameter_mm"});
  ExpectError(ParsePipeCatalogCsv(header + "A,DN9000,9000,2\n", "c.csv"), {"line 2", "(0, 5000]"});
  ExpectError(ParsePipeCatalogCsv(header + "A,DN50,nan,2\n", "c.csv"), {"line 2", "outside_diameter_mm"});
  ExpectError(ParsePipeCatalogCsv(header + "A,DN50,inf,2\n", "c.csv"), {"line 2", "outside_diameter_mm"});
  ExpectError(ParsePipeCatalogCsv(header + "A,DN50,60.3,40\n", "c.csv"), {"line 2", "wall_thickness_mm"});
  ExpectError(ParsePipeCatalogCsv(header + ",DN50,60.3,2\n", "c.csv"), {"line 2", "standard: empty"});
  ExpectError(ParsePipeCatalogCsv(header + "A,,60.3,2\n", "c.csv"), {"line 2", "nominal: empty"});
  ExpectError(ParsePipeCatalogCsv(header + "A,DN50,60.3\n", "c.csv"), {"line 2", "3 fields"});
  ExpectError(ParsePipeCatalogCsv(header + "A,\"DN50,60.3,2\n", "c.csv"), {"line 2", "quote"});
  ExpectError(ParsePipeCatalogCsv(header + "A,DN50,60.3,2\nA,DN50,61.0,2\n", "c.csv"),
              {"line 3", "different outside diameter", "line 2"});
  ExpectError(ParsePipeCatalogCsv(header + "A,DN50,60.3,\nA,DN50,60.3,\n", "c.csv"), {"line 3", "repeats"});
  ExpectError(ParsePipeCatalogCsv("standard,nominal\nA,DN50\n", "c.csv"),
              {"c.csv: line 1", "outside_diameter_mm"});
  ExpectError(ParsePipeCatalogCsv(header, "c.csv"), {"c.csv", "no pipe sizes"});
  ExpectError(ParsePipeCatalogCsv("# only a comment\n", "c.csv"), {"c.csv", "no header"});
  ExpectError(ParsePipeCatalogCsv("", "c.csv"), {"c.csv", "no header"});
}

TEST(ParsePipeCatalogJson, ArrayOrSizesObject) {
  const std::string array = R"([{"standard": "EN 10220", "nominal": "DN100", "outside_diameter_mm": 114.3},
      {"standard": "EN 10220", "nominal": "DN100", "outside_diameter_mm": 114.3, "wall_thickness_mm": 3.6, "schedule": "A"},
      {"standard": "EN 10220", "nominal": "DN100", "outside_diameter_mm": 114.3, "wall_thickness_mm": 6.3, "schedule": "B"}])";
  auto a = ParsePipeCatalogJson(array, "a.json");
  ASSERT_TRUE(a.ok()) << a.error().ToString();
  EXPECT_EQ(a->catalog.size(), 1u);
  EXPECT_EQ(a->walls.size(), 2u);
  const std::string object = R"({"name": "site", "sizes": [
      {"standard": "Site", "nominal": "NPS 2-1/2", "outside_diameter_mm": 73.0, "nominal_size_mm": 65}]})";
  auto o = ParsePipeCatalogJson(object, "o.json");
  ASSERT_TRUE(o.ok()) << o.error().ToString();
  ASSERT_EQ(o->catalog.size(), 1u);
  EXPECT_NEAR(o->catalog.sizes()[0].nominal_size_m, 0.065, 1e-12);  // the column wins over the name
}

TEST(ParsePipeCatalogJson, ErrorsNameElementAndField) {
  ExpectError(ParsePipeCatalogJson(R"([{"standard": "A", "nominal": "DN5", "outside_diameter_mm": "10"}])", "j.json"),
              {"j.json: [0]", "outside_diameter_mm: not a number"});
  ExpectError(ParsePipeCatalogJson(R"({"sizes": [{"standard": "A", "nominal": "DN5", "outside_diameter_mm": 10},
      {"standard": "A", "nominal": "DN6", "outside_diameter_mm": 1e9}]})", "j.json"),
              {"j.json: sizes[1]", "outside_diameter_mm"});
  ExpectError(ParsePipeCatalogJson(R"({"sizes": [{"standard": 5, "nominal": "DN5"}]})", "j.json"),
              {"sizes[0]", "standard: not a string"});
  ExpectError(ParsePipeCatalogJson(R"([{"standard": "A", "nominal": "DN5"}])", "j.json"),
              {"[0]", "outside_diameter_mm: missing"});
  ExpectError(ParsePipeCatalogJson(R"([1, 2])", "j.json"), {"[0]", "expected an object"});
  ExpectError(ParsePipeCatalogJson(R"({"pipes": []})", "j.json"), {"no \"sizes\""});
  ExpectError(ParsePipeCatalogJson(R"({"sizes": 3})", "j.json"), {"expected an array"});
  ExpectError(ParsePipeCatalogJson(R"([])", "j.json"), {"no pipe sizes"});
  ExpectError(ParsePipeCatalogJson(R"([{"standard": "A",)", "j.json"), {"j.json: byte", "not valid JSON"});
}

TEST(ReadPipeCatalogFile, ChoosesTheFormatByContent) {
  TempDir dir;
  const std::string json = dir.File("blob1");
  WriteFile(json, "\n  [{\"standard\": \"A\", \"nominal\": \"DN50\", \"outside_diameter_mm\": 60.3}]");
  auto j = ReadPipeCatalogFile(json);
  ASSERT_TRUE(j.ok()) << j.error().ToString();
  EXPECT_EQ(j->catalog.size(), 1u);
  const std::string csv = dir.File("blob2");
  WriteFile(csv, "standard,nominal,outside_diameter_mm\nA,DN50,60.3\nA,DN65,76.1\n");
  auto c = ReadPipeCatalogFile(csv);
  ASSERT_TRUE(c.ok()) << c.error().ToString();
  EXPECT_EQ(c->catalog.size(), 2u);
  const std::string binary = dir.File("blob3");
  WriteFile(binary, std::string("standard\0\x01", 10));
  ExpectError(ReadPipeCatalogFile(binary), {"blob3", "binary"});
  auto missing = ReadPipeCatalogFile(dir.File("none"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
}

TEST(NominalSizeFromName, NpsAndDnNames) {
  EXPECT_NEAR(NominalSizeFromName("NPS 1/8"), 0.125 * 0.0254, 1e-12);
  EXPECT_NEAR(NominalSizeFromName("NPS 1 1/4"), 1.25 * 0.0254, 1e-12);
  EXPECT_NEAR(NominalSizeFromName("nps 2-1/2"), 2.5 * 0.0254, 1e-12);
  EXPECT_NEAR(NominalSizeFromName("NPS 48"), 48 * 0.0254, 1e-12);
  EXPECT_NEAR(NominalSizeFromName("DN 1200"), 1.2, 1e-12);
  EXPECT_NEAR(NominalSizeFromName("dn15"), 0.015, 1e-12);
  EXPECT_EQ(NominalSizeFromName("DN"), 0.0);
  EXPECT_EQ(NominalSizeFromName("DN15x"), 0.0);
  EXPECT_EQ(NominalSizeFromName("NPS 1/0"), 0.0);
  EXPECT_EQ(NominalSizeFromName("22x1"), 0.0);
}

}  // namespace
}  // namespace asbuilt::catalog
