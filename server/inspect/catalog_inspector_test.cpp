#include "server/inspect/catalog_inspector.h"

#include <gtest/gtest.h>

#include "asbuilt/v1/datasets.pb.h"
#include "server/inspect/dataset_inspector.h"
#include "tests/support/test_support.h"

namespace asbuilt::inspect {
namespace {

using ::asbuilt::testing::TempDir;
using ::asbuilt::testing::WriteFile;

TEST(InspectPipeCatalog, CsvAndJsonSizesAndStandards) {
  TempDir dir;
  const std::string csv = dir.File("c");
  WriteFile(csv, "standard;nominal;outside_diameter_mm\nEN 10220;DN50;60,3\nSite;22x1;22\nEN 10220;DN65;76,1\n");
  auto c = InspectDataset(storage::DatasetKind::kPipeCatalog, csv);
  ASSERT_TRUE(c.ok()) << c.error().ToString();
  EXPECT_EQ(c->format(), "csv");
  EXPECT_EQ(c->pipe_catalog().size_count(), 3u);
  ASSERT_EQ(c->pipe_catalog().standards_size(), 2);
  EXPECT_EQ(c->pipe_catalog().standards(0), "Site");  // smallest OD first
  EXPECT_EQ(c->pipe_catalog().standards(1), "EN 10220");

  const std::string json = dir.File("j");
  WriteFile(json, R"({"sizes": [{"standard": "ASME B36.10M", "nominal": "NPS 2", "outside_diameter_mm": 60.3}]})");
  auto j = InspectPipeCatalog(json);
  ASSERT_TRUE(j.ok()) << j.error().ToString();
  EXPECT_EQ(j->format(), "json");
  EXPECT_EQ(j->pipe_catalog().size_count(), 1u);
}

TEST(InspectPipeCatalog, BadRowsWrongKindAndEmpty) {
  TempDir dir;
  const std::string bad = dir.File("bad");
  WriteFile(bad, "standard,nominal,outside_diameter_mm\nA,DN50,-1\n");
  auto b = InspectPipeCatalog(bad);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(b.error().message.find(bad + ": line 2: outside_diameter_mm"), std::string::npos) << b.error().message;

  const std::string ifc = dir.File("ifc");
  WriteFile(ifc, "ISO-10303-21;\nHEADER;\n");
  auto i = InspectDataset(storage::DatasetKind::kPipeCatalog, ifc);
  ASSERT_FALSE(i.ok());
  EXPECT_NE(i.error().message.find("looks like an IFC/STEP-21 model, not a pipe catalog"), std::string::npos)
      << i.error().message;

  const std::string empty = dir.File("empty");
  WriteFile(empty, "");
  auto e = InspectPipeCatalog(empty);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("empty"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::inspect
