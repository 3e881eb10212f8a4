#include "server/inspect/design_model_inspector.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "asbuilt/v1/datasets.pb.h"
#include "server/inspect/dataset_inspector.h"
#include "tests/support/test_support.h"

namespace asbuilt::inspect {
namespace {

using ::asbuilt::testing::TempDir;
using ::asbuilt::testing::WriteFile;

// An IFC2X3 model the way DDS-CAD writes heating: pipes and fittings as
// IfcFlowSegment / IfcFlowFitting, typed by relations that come before and
// after them; plus a cable segment, a direct IfcPipeSegment, a duct and an
// untyped flow segment.
std::string SmallIfc(const std::string& schema = "IFC2X3") {
  return "ISO-10303-21;\n"
         "HEADER;\n"
         "FILE_DESCRIPTION(('ViewDefinition [CoordinationView]'),'2;1');\n"
         "FILE_NAME('heating.ifc','2024-01-01T00:00:00',('A. User'),('Firm'),'IFC lib 1.0',"
         "'Pl\\X\\E4ne CAD 7; build 3','');\n"
         "FILE_SCHEMA(('" + schema + "'));\n"
         "ENDSEC;\n"
         "DATA;\n"
         "#1=IFCPROJECT('0001',$,'P',$,$,$,$,$,$);\n"
         "#10=IFCRELDEFINESBYTYPE('r1',$,$,$,(#20,#21,#22),#30);\n"
         "#20=IFCFLOWSEGMENT('s1',$,'1.1',$,$,$,$,$);\n"
         "#21 = IFCFLOWSEGMENT('s2',$,'1.2',$,$,$,$,$);\n"
         "#22=IFCFLOWSEGMENT('s3',$,'1;3 /* not a comment */',$,$,$,$,$);\n"
         "#23=IFCFLOWSEGMENT('cable',$,$,$,$,$,$,$);\n"
         "#24=IFCFLOWSEGMENT('untyped',$,$,$,$,$,$,$);\n"
         "#25=IFCFLOWFITTING('f1',$,$,$,$,$,$,$);\n"
         "#26=IFCFLOWFITTING('f2',$,$,$,$,$,$,$);\n"
         "/* a comment; between entities */\n"
         "#27=IFCPIPESEGMENT('p',$,$,$,$,$,$,$,.RIGIDSEGMENT.);\n"
         "#28=IFCDUCTSEGMENT('d',$,$,$,$,$,$,$,.RIGIDSEGMENT.);\n"
         "#29=IFCPIPEFITTING('pf',$,$,$,$,$,$,$,.BEND.);\n"
         "#30=IFCPIPESEGMENTTYPE('t1',$,'Cu 22x1',$,$,$,$,$,$,.RIGIDSEGMENT.);\n"
         "#31=IFCCABLESEGMENTTYPE('t2',$,'NYM',$,$,$,$,$,$,.CABLESEGMENT.);\n"
         "#32=IFCPIPEFITTINGTYPE('t3',$,'Bogen',$,$,$,$,$,$,.BEND.);\n"
         "#40=IFCRELDEFINESBYTYPE('r2',$,$,$,(#23),#31);\n"
         "#41=IFCRELDEFINESBYTYPE('r3',$,$,$,(#25,#26,#20),#32);\n"
         "#42=IFCRELDEFINESBYTYPE('r4',$,$,$,(#21),#30);\n"  // #21 typed twice: counted once
         "#50=(IFCLENGTHMEASURE(1.)IFCREPRESENTATIONITEM());\n"
         "ENDSEC;\n"
         "END-ISO-10303-21;\n";
}

TEST(InspectDesignModel, CountsEntitiesAndTypedPipesFittingsDucts) {
  TempDir dir;
  const std::string path = dir.File("model");
  WriteFile(path, SmallIfc());
  auto m = InspectDataset(storage::DatasetKind::kDesignModel, path);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->format(), "ifc");
  const auto& d = m->design_model();
  EXPECT_EQ(d.schema(), "IFC2X3");
  EXPECT_EQ(d.entity_count(), 19u);
  EXPECT_EQ(d.pipe_segment_count(), 4u);  // #20 #21 #22 by type + #27
  EXPECT_EQ(d.duct_segment_count(), 1u);
  EXPECT_EQ(d.fitting_count(), 3u);       // #25 #26 by type + #29 (#20 is a segment, not a fitting)
  EXPECT_EQ(d.authoring_application(), "Pl\xC3\xA4ne CAD 7; build 3");
}

TEST(InspectDesignModel, SchemaNamesPassThroughAndPreprocessorIsTheFallback) {
  TempDir dir;
  for (const std::string schema : {"IFC4", "IFC4X3_ADD2"}) {
    const std::string path = dir.File("m");
    WriteFile(path, SmallIfc(schema));
    auto m = InspectDesignModel(path);
    ASSERT_TRUE(m.ok()) << m.error().ToString();
    EXPECT_EQ(m->design_model().schema(), schema);
  }
  const std::string path = dir.File("noapp");
  WriteFile(path, "ISO-10303-21;HEADER;FILE_NAME('x','t',(''),(''),'Exporter 2.1','','');"
                  "FILE_SCHEMA(('IFC4'));ENDSEC;DATA;ENDSEC;END-ISO-10303-21;");
  auto m = InspectDesignModel(path);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->design_model().authoring_application(), "Exporter 2.1");
  EXPECT_EQ(m->design_model().entity_count(), 0u);
}

TEST(InspectDesignModel, TruncatedAndMalformedIfcAreInvalidData) {
  TempDir dir;
  const std::string full = SmallIfc();
  const auto expect_invalid = [&](const std::string& bytes, std::string_view part) {
    const std::string path = dir.File("bad");
    WriteFile(path, bytes);
    auto m = InspectDesignModel(path);
    ASSERT_FALSE(m.ok()) << part;
    EXPECT_EQ(m.error().code, ErrorCode::kInvalidData);
    EXPECT_NE(m.error().message.find(path), std::string::npos) << m.error().message;
    EXPECT_NE(m.error().message.find(part), std::string::npos) << m.error().message;
  };
  expect_invalid(full.substr(0, full.size() / 2), "truncated");
  expect_invalid(full.substr(0, full.find("ENDSEC;\nEND-ISO")), "END-ISO-10303-21");
  expect_invalid("ISO-10303-21;HEADER;FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));ENDSEC;DATA;ENDSEC;END-ISO-10303-21;",
                 "schema 'AUTOMOTIVE_DESIGN', not an IFC model");
  expect_invalid("ISO-10303-21;HEADER;ENDSEC;DATA;ENDSEC;END-ISO-10303-21;", "no FILE_SCHEMA");
  expect_invalid("ISO-10303-21;HEADER;FILE_SCHEMA(('IFC4'));ENDSEC;END-ISO-10303-21;", "no DATA");
  expect_invalid("ISO-10303-21;HEADER;FILE_SCHEMA(('IFC4'));ENDSEC;DATA;IFCWALL();ENDSEC;END-ISO-10303-21;",
                 "byte 54: expected an entity instance");
  expect_invalid("ISO-10303-21;#1=IFCWALL();END-ISO-10303-21;", "byte 13: expected HEADER");
  expect_invalid("ISO-10303-21;HEADER;FILE_SCHEMA(('IFC4'));ENDSEC;DATA;ENDSEC;END-ISO-10303-21;#1=X();",
                 "after END-ISO-10303-21");
}

TEST(InspectDesignModel, DimensionsJsonMustBeAnObject) {
  TempDir dir;
  const std::string ok = dir.File("dims");
  WriteFile(ok, R"({"components": [{"id": "beam-1", "length_m": 12.0}]})");
  auto m = InspectDataset(storage::DatasetKind::kDesignModel, ok);
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->format(), "json");
  EXPECT_EQ(m->design_model().schema(), "dimensions-json");
  EXPECT_EQ(m->design_model().entity_count(), 0u);

  const std::string array = dir.File("array");
  WriteFile(array, "[1, 2]");
  auto a = InspectDesignModel(array);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(a.error().message.find("must be an object"), std::string::npos);

  const std::string broken = dir.File("broken");
  WriteFile(broken, "{\"a\": ");
  auto b = InspectDesignModel(broken);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find(broken + ": byte"), std::string::npos) << b.error().message;
}

TEST(InspectDesignModel, WrongKindAndEmpty) {
  TempDir dir;
  const std::string ply = dir.File("cloud");
  WriteFile(ply, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n");
  auto p = InspectDataset(storage::DatasetKind::kDesignModel, ply);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(p.error().message.find("looks like a PLY point cloud, not a design model"), std::string::npos)
      << p.error().message;
  const std::string text = dir.File("text");
  WriteFile(text, "standard,nominal,outside_diameter_mm\n");
  auto t = InspectDesignModel(text);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("looks like a text file"), std::string::npos);
  const std::string empty = dir.File("empty");
  WriteFile(empty, "");
  auto e = InspectDesignModel(empty);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("empty"), std::string::npos);
}

}  // namespace
}  // namespace asbuilt::inspect

namespace asbuilt::inspect {
namespace {

// Random byte changes (fixed seed): the scan returns metadata or
// kInvalidData naming the file, never crashes.
TEST(InspectDesignModel, RandomCorruptionIsReadOrInvalidData) {
  TempDir dir;
  const std::string original = SmallIfc();
  std::mt19937 rng(5);
  std::uniform_int_distribution<size_t> where(0, original.size() - 1);
  const std::string alphabet = "#=();,'/*\\$X0A \n";
  std::uniform_int_distribution<size_t> pick(0, alphabet.size() - 1);
  const std::string path = dir.File("fuzz");
  for (int round = 0; round < 1500; ++round) {
    std::string bytes = original;
    for (int k = 0; k < 1 + round % 3; ++k) bytes[where(rng)] = alphabet[pick(rng)];
    WriteFile(path, bytes);
    auto m = InspectDesignModel(path);
    if (!m.ok()) {
      ASSERT_EQ(m.error().code, ErrorCode::kInvalidData) << m.error().message;
      ASSERT_NE(m.error().message.find(path), std::string::npos) << m.error().message;
    }
  }
}

}  // namespace
}  // namespace asbuilt::inspect
