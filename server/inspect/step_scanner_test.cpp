#include "server/inspect/step_scanner.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace asbuilt::inspect {
namespace {

using ::asbuilt::testing::TempDir;
using ::asbuilt::testing::WriteFile;

struct Scanned {
  Status status;
  std::vector<std::string> texts;
  std::vector<uint64_t> offsets;
  std::vector<bool> complete;
};

Scanned Scan(const std::string& path, bool want_all = false) {
  Scanned out;
  StepCallbacks callbacks;
  callbacks.want_full = [&](std::string_view head) { return want_all || head.rfind("KEEP", 0) == 0; };
  callbacks.on_statement = [&](const StepStatement& s) {
    out.texts.emplace_back(s.text);
    out.offsets.push_back(s.offset);
    out.complete.push_back(s.complete);
    return Status::Ok();
  };
  out.status = ScanStepFile(path, callbacks);
  return out;
}

TEST(ScanStepFile, SplitsAtSemicolonsOutsideStringsAndComments) {
  TempDir dir;
  const std::string path = dir.File("a.ifc");
  WriteFile(path, "ISO-10303-21;\n/* a comment; with ; */HEADER;\n#1=A('x;y','it''s;');\n  #2 = B(/*c*/1);\n");
  const Scanned s = Scan(path);
  ASSERT_TRUE(s.status.ok()) << s.status.error().ToString();
  ASSERT_EQ(s.texts.size(), 4u);
  EXPECT_EQ(s.texts[0], "ISO-10303-21");
  EXPECT_EQ(s.texts[1], "HEADER");
  EXPECT_EQ(s.texts[2], "#1=A('x;y','it''s;')");
  EXPECT_EQ(s.texts[3], "#2 = B(1)");
  EXPECT_EQ(s.offsets[0], 0u);
  EXPECT_EQ(s.offsets[3], std::string("ISO-10303-21;\n/* a comment; with ; */HEADER;\n#1=A('x;y','it''s;');\n  ").size());
}

TEST(ScanStepFile, KeepsOnlyTheHeadUnlessAsked) {
  TempDir dir;
  const std::string path = dir.File("b.ifc");
  const std::string long_args(10000, 'x');
  WriteFile(path, "#1=SKIP('" + long_args + "');KEEP('" + long_args + "');a/b;");
  const Scanned s = Scan(path);
  ASSERT_TRUE(s.status.ok()) << s.status.error().ToString();
  ASSERT_EQ(s.texts.size(), 3u);
  EXPECT_EQ(s.texts[0].size(), kStepHeadBytes);
  EXPECT_FALSE(s.complete[0]);
  EXPECT_EQ(s.texts[1].size(), long_args.size() + 8);
  EXPECT_TRUE(s.complete[1]);
  EXPECT_EQ(s.texts[2], "a/b");  // a lone '/' is not a comment
}

TEST(ScanStepFile, CommentMarkersAcrossChunkBordersAndInsideStrings) {
  TempDir dir;
  const std::string path = dir.File("c.ifc");
  // The '/' of "/*" sits at the end of the first 64 KiB chunk.
  std::string text = "A('" + std::string(65536 - 7, 'p') + "');";
  text += "/* skipped; */B('/* not a comment */');";
  ASSERT_EQ(text[65536 - 1], '/');
  WriteFile(path, text);
  const Scanned s = Scan(path, true);
  ASSERT_TRUE(s.status.ok()) << s.status.error().ToString();
  ASSERT_EQ(s.texts.size(), 2u);
  EXPECT_EQ(s.texts[1], "B('/* not a comment */')");
}

TEST(ScanStepFile, TruncationsAreInvalidDataWithTheByte) {
  TempDir dir;
  const std::string a = dir.File("a");
  WriteFile(a, "ISO-10303-21;\n#1=A('never closed);\n");
  Scanned s = Scan(a);
  ASSERT_FALSE(s.status.ok());
  EXPECT_EQ(s.status.error().code, ErrorCode::kInvalidData);
  EXPECT_NE(s.status.error().message.find(a + ": byte 19: truncated: a string"), std::string::npos)
      << s.status.error().message;
  const std::string b = dir.File("b");
  WriteFile(b, "ISO-10303-21;\n#1=A(1);\n/* open comment");
  s = Scan(b);
  ASSERT_FALSE(s.status.ok());
  EXPECT_NE(s.status.error().message.find("byte 23: truncated: a comment"), std::string::npos) << s.status.error().message;
  const std::string c = dir.File("c");
  WriteFile(c, "ISO-10303-21;\n#1=A(1);\n#2=B(");
  s = Scan(c);
  ASSERT_FALSE(s.status.ok());
  EXPECT_NE(s.status.error().message.find("byte 23: truncated: the last statement"), std::string::npos)
      << s.status.error().message;
}

TEST(ScanStepFile, CallbackErrorsStopTheScanAndCancelWorks) {
  TempDir dir;
  const std::string path = dir.File("a");
  WriteFile(path, "A;B;C;");
  int seen = 0;
  StepCallbacks callbacks;
  callbacks.on_statement = [&](const StepStatement&) -> Status {
    if (++seen == 2) return MakeError(ErrorCode::kInvalidData, "stop");
    return Status::Ok();
  };
  Status s = ScanStepFile(path, callbacks);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(seen, 2);
  callbacks.on_statement = [](const StepStatement&) { return Status::Ok(); };
  const Progress cancel([](std::string_view, double) { return false; });
  Status c = ScanStepFile(path, callbacks, cancel);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::kCancelled);
  Status missing = ScanStepFile(dir.File("none"), callbacks);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
}

}  // namespace
}  // namespace asbuilt::inspect
