#include "core/bim/step21_file.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/support/test_support.h"

namespace asbuilt::bim {
namespace {

const char* const kSmall =
    "ISO-10303-21;\n"
    "HEADER;\n"
    "/* a comment; with a semicolon */\n"
    "FILE_DESCRIPTION(('ViewDefinition [CoordinationView]'),'2;1');\n"
    "FILE_NAME('a.ifc','2020-01-01T00:00:00',('me'),('org'),'pp','app','');\n"
    "FILE_SCHEMA(('IFC2X3'));\n"
    "ENDSEC;\n"
    "DATA;\n"
    "#1=IFCPROJECT('3sQ$8adVyHseOb00sJH0zG',#2,'It''s (a) \\X2\\00E4\\X0\\',$,$,$,$,(#4),#7);\n"
    "#2 = IFCOWNERHISTORY(#8,\n   #9,$,.NOCHANGE.,$,$,$,1217364236);\n"
    "#10=(IFCLENGTHMEASURE()IFCNAMEDUNIT(*,.LENGTHUNIT.));\n"
    "#7=IFCUNITASSIGNMENT((#12));\n"
    "#12=IFCSIUNIT(*,.LENGTHUNIT.,.MILLI.,.METRE.);\n"
    "#13=IFCPROPERTYSINGLEVALUE('Width',$,IFCLENGTHMEASURE(2.5E-1),$);\n"
    "#14=IFCFOO(\"0F3\",-12,+3.,(),((1,2),(3)));\n"
    "ENDSEC;\n"
    "END-ISO-10303-21;\n";

TEST(Step21File, IndexesEveryInstanceWithItsExactSpan) {
  Result<Step21File> f = Step21File::Parse(kSmall, "small.ifc");
  ASSERT_TRUE(f.ok()) << f.error().message;
  ASSERT_EQ(f->schemas().size(), 1u);
  EXPECT_EQ(f->schemas()[0], "IFC2X3");
  ASSERT_EQ(f->entities().size(), 7u);
  EXPECT_EQ(f->max_id(), 14);
  const StepEntity* owner = f->Find(2);
  ASSERT_NE(owner, nullptr);
  EXPECT_EQ(owner->type, "IFCOWNERHISTORY");
  EXPECT_EQ(f->Raw(*owner), "#2 = IFCOWNERHISTORY(#8,\n   #9,$,.NOCHANGE.,$,$,$,1217364236);");
  EXPECT_EQ(f->LineOf(owner->offset), 10u);
  const StepEntity* complex = f->Find(10);
  ASSERT_NE(complex, nullptr);
  EXPECT_TRUE(complex->complex);
  EXPECT_EQ(f->ArgsText(*complex), "(IFCLENGTHMEASURE()IFCNAMEDUNIT(*,.LENGTHUNIT.))");
  EXPECT_EQ(f->Arguments(*complex).error().code, ErrorCode::kUnsupportedFormat);
  EXPECT_EQ(f->IdsOfType("IFCSIUNIT"), std::vector<int64_t>{12});
  EXPECT_EQ(f->Find(3), nullptr);
}

TEST(Step21File, ParsesArgumentValuesOnDemand) {
  Result<Step21File> f = Step21File::Parse(kSmall);
  ASSERT_TRUE(f.ok()) << f.error().message;
  Result<std::vector<StepValue>> project = f->Arguments(*f->Find(1));
  ASSERT_TRUE(project.ok()) << project.error().message;
  ASSERT_EQ(project->size(), 9u);
  EXPECT_EQ((*project)[0].text, "3sQ$8adVyHseOb00sJH0zG");
  EXPECT_EQ((*project)[1].Ref(), 2);
  EXPECT_EQ((*project)[2].text, "It's (a) \xC3\xA4");
  EXPECT_TRUE((*project)[3].IsNull());
  ASSERT_EQ((*project)[7].kind, StepValue::Kind::kList);
  EXPECT_EQ((*project)[7].items[0].Ref(), 4);
  Result<std::vector<StepValue>> unit = f->Arguments(*f->Find(12));
  ASSERT_TRUE(unit.ok());
  EXPECT_EQ((*unit)[0].kind, StepValue::Kind::kDerived);
  EXPECT_EQ((*unit)[2].text, "MILLI");
  Result<std::vector<StepValue>> prop = f->Arguments(*f->Find(13));
  ASSERT_TRUE(prop.ok());
  EXPECT_EQ((*prop)[2].kind, StepValue::Kind::kTyped);
  EXPECT_EQ((*prop)[2].text, "IFCLENGTHMEASURE");
  EXPECT_EQ((*prop)[2].Number(), 0.25);
  Result<std::vector<StepValue>> foo = f->Arguments(*f->Find(14));
  ASSERT_TRUE(foo.ok()) << foo.error().message;
  EXPECT_EQ((*foo)[0].kind, StepValue::Kind::kBinary);
  EXPECT_EQ((*foo)[0].text, "0F3");
  EXPECT_EQ((*foo)[1].integer, -12);
  EXPECT_EQ((*foo)[2].kind, StepValue::Kind::kReal);
  EXPECT_EQ((*foo)[2].real, 3.0);
  EXPECT_TRUE((*foo)[3].items.empty());
  ASSERT_EQ((*foo)[4].items.size(), 2u);
  EXPECT_EQ((*foo)[4].items[0].items[1].integer, 2);
}

TEST(Step21File, WritesTheInputBackByteForByte) {
  Result<Step21File> f = Step21File::Parse(kSmall);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(Step21Edits(*f).Write(), kSmall);
}

TEST(Step21File, ReplacesInPlaceAndAppendsAboveTheMaxId) {
  Result<Step21File> f = Step21File::Parse(kSmall);
  ASSERT_TRUE(f.ok());
  Step21Edits edits(*f);
  ASSERT_TRUE(edits.Replace(2, "IFCOWNERHISTORY", "#8,#9,$,.MODIFIED.,$,$,$,1").ok());
  EXPECT_EQ(edits.Replace(2, "IFCOWNERHISTORY", "").error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(edits.Replace(99, "X", "").error().code, ErrorCode::kNotFound);
  EXPECT_EQ(edits.Replace(10, "X", "").error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(edits.Append("IFCCARTESIANPOINT", "(0.,0.,0.)"), 15);
  EXPECT_EQ(edits.Append("IFCDIRECTION", "(0.,0.,1.)"), 16);
  const std::string out = edits.Write();
  Result<Step21File> again = Step21File::Parse(out);
  ASSERT_TRUE(again.ok()) << again.error().message;
  ASSERT_EQ(again->entities().size(), 9u);
  EXPECT_EQ(again->Raw(*again->Find(2)), "#2=IFCOWNERHISTORY(#8,#9,$,.MODIFIED.,$,$,$,1);");
  EXPECT_EQ(again->Raw(*again->Find(16)), "#16=IFCDIRECTION((0.,0.,1.));");
  for (const StepEntity& e : f->entities()) {
    if (e.id == 2) continue;
    EXPECT_EQ(again->Raw(*again->Find(e.id)), f->Raw(e)) << e.id;
  }
  EXPECT_LT(out.find("#16="), out.rfind("ENDSEC;"));
}

void ExpectInvalid(const std::string& text, const std::string& fragment) {
  Result<Step21File> f = Step21File::Parse(text, "bad.ifc");
  ASSERT_FALSE(f.ok()) << "accepted: " << fragment;
  EXPECT_EQ(f.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(f.error().message.find("bad.ifc: byte "), std::string::npos) << f.error().message;
  EXPECT_NE(f.error().message.find(fragment), std::string::npos) << f.error().message;
}

TEST(Step21File, RejectsBrokenFilesNamingTheOffset) {
  const std::string good = kSmall;
  ExpectInvalid("", "expected ISO-10303-21");
  ExpectInvalid("PLY\n", "expected ISO-10303-21");
  for (size_t cut : {size_t{30}, size_t{200}, good.find("#13"), good.find("#14") + 10, good.size() - 25,
                     good.size() - 3})
    ExpectInvalid(good.substr(0, cut), "truncated");
  ExpectInvalid("ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n", "no FILE_SCHEMA");
  ExpectInvalid("ISO-10303-21;\nHEADER;\nFILE_SCHEMA(('IFC4'));\nENDSEC;\nEND-ISO-10303-21;\n", "expected DATA");
  std::string duplicate = good;
  duplicate.insert(duplicate.find("#13="), "#7=IFCFOO();\n");
  ExpectInvalid(duplicate, "duplicate instance #7");
  std::string missing_semicolon = good;
  missing_semicolon.erase(missing_semicolon.find("#12") - 2, 1);
  ExpectInvalid(missing_semicolon, "expected ';'");
  std::string no_number = good;
  no_number.replace(no_number.find("\n#12=") + 1, 3, "#x2");
  ExpectInvalid(no_number, "bad instance number");
  // Line numbers point at the instance.
  Result<Step21File> f = Step21File::Parse(duplicate, "bad.ifc");
  EXPECT_NE(f.error().message.find("(line 15)"), std::string::npos) << f.error().message;
}

TEST(Step21File, ValueErrorsNameTheInstance) {
  std::string text = kSmall;
  text.replace(text.find("1217364236"), 10, "12x3");
  Result<Step21File> f = Step21File::Parse(text, "v.ifc");
  ASSERT_TRUE(f.ok());  // values are parsed on demand, not on load
  Result<std::vector<StepValue>> args = f->Arguments(*f->Find(2));
  ASSERT_FALSE(args.ok());
  EXPECT_EQ(args.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(args.error().message.find("v.ifc: #2 (line 10)"), std::string::npos) << args.error().message;
}

TEST(Step21File, ReadNamesAMissingFile) {
  Result<Step21File> f = Step21File::Read("/nonexistent/x.ifc");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().code, ErrorCode::kNotFound);
}

TEST(Step21File, RealFilesRoundTripByteForByte) {
  ASBUILT_REQUIRE_REAL_DATA(heating, "ifc2x3-dds-heating/Heizung_080729.Ifc");
  for (const std::filesystem::path& path :
       {heating, heating.parent_path() / "Elektro_080729.Ifc",
        heating.parent_path().parent_path() / "ifc4-tricad-heat-exchanger/B01_2_HeatExchanger_Pipes.ifc"}) {
    Result<Step21File> f = Step21File::Read(path.string());
    ASSERT_TRUE(f.ok()) << f.error().message;
    EXPECT_EQ(Step21Edits(*f).Write(), f->text()) << path;
    size_t parsed = 0;
    for (const StepEntity& e : f->entities()) parsed += f->Arguments(e).ok() ? 1 : 0;
    EXPECT_EQ(parsed, f->entities().size()) << path;
  }
}

}  // namespace
}  // namespace asbuilt::bim
