#include "server/storage/safe_names.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace asbuilt::storage {
namespace {

using namespace std::string_literals;

TEST(SafeNames, NewIdsHaveThePrefixAreValidAndDistinct) {
  std::set<std::string> seen;
  for (IdKind kind : {IdKind::kDataset, IdKind::kUpload, IdKind::kJob, IdKind::kArtifact, IdKind::kApiToken}) {
    for (int i = 0; i < 200; ++i) {
      const std::string id = NewId(kind);
      EXPECT_EQ(id.substr(0, IdPrefix(kind).size()), IdPrefix(kind));
      EXPECT_TRUE(ValidateId(id, kind, "id").ok()) << id;
      EXPECT_TRUE(seen.insert(id).second) << "duplicate " << id;
    }
  }
  EXPECT_EQ(NewId(IdKind::kJob).size(), 4u + 32u);
}

TEST(SafeNames, IdOfTheWrongKindOrShapeIsRefusedNamingTheField) {
  const std::string job = NewId(IdKind::kJob);
  auto wrong_kind = ValidateId(job, IdKind::kDataset, "dataset_id");
  ASSERT_FALSE(wrong_kind.ok());
  EXPECT_EQ(wrong_kind.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(wrong_kind.error().message.rfind("dataset_id: ", 0), 0u) << wrong_kind.error().message;

  const std::string bad[] = {
      "",
      "ds_",
      "ds_" + std::string(31, 'a'),
      "ds_" + std::string(33, 'a'),
      "ds_" + std::string(32, 'A'),          // uppercase
      "ds_" + std::string(30, 'a') + "/.",   // separator
      "ds_" + std::string(30, 'a') + "..",
      "ds_../../../../etc/passwd000000000",
      "ds_" + std::string(31, 'a') + "\0"s,  // NUL
      "DS_" + std::string(32, 'a'),
  };
  for (const auto& id : bad) {
    EXPECT_EQ(ValidateId(id, IdKind::kDataset, "id").error().code, ErrorCode::kInvalidArgument) << id;
  }
}

TEST(SafeNames, UnicodeDisplayNamesAreAllowed) {
  for (const char* name : {"scan 1", "Halle Süd – Achse 3", "配管スキャン", "köln.ply", "a",
                           "\xF0\x9F\x8F\x97 site", "name.with.dots", "...x"}) {
    EXPECT_TRUE(ValidateName(name, "name").ok()) << name;
  }
  EXPECT_TRUE(ValidateName(std::string(kMaxNameBytes, 'x'), "name").ok());
}

TEST(SafeNames, PathTraversalAndControlCharactersAreRefused) {
  const std::string bad[] = {
      "",
      ".",
      "..",
      "../etc/passwd",
      "..\\windows\\system32",
      "a/b",
      "/absolute",
      "dir\\file",
      "nul\0byte"s,
      "new\nline",
      "tab\there",
      "del\x7F",
      "c1\xC2\x85next-line",              // U+0085
      "bidi\xE2\x80\xAEgnp.exe",          // U+202E right-to-left override
      "isolate\xE2\x81\xA6x",             // U+2066
      "line\xE2\x80\xA8sep",              // U+2028
      "\xEF\xBB\xBF" "bom",               // U+FEFF
      " leading",
      "trailing ",
      std::string(kMaxNameBytes + 1, 'x'),
      "bad\xFFutf8",
      "overlong\xC0\xAF",                 // overlong '/'
      "overlong\xE0\x80\xAF",
      "surrogate\xED\xA0\x80",
      "truncated\xE2\x82",
      "beyond\xF4\x90\x80\x80",           // > U+10FFFF
  };
  for (const auto& name : bad) {
    auto st = ValidateName(name, "dataset.name");
    ASSERT_FALSE(st.ok()) << name;
    EXPECT_EQ(st.error().code, ErrorCode::kInvalidArgument);
    EXPECT_EQ(st.error().message.rfind("dataset.name: ", 0), 0u) << st.error().message;
  }
  EXPECT_NE(ValidateName("bad\xFFutf8", "n").error().message.find("byte 3"), std::string::npos);
  EXPECT_NE(ValidateName("a/b", "n").error().message.find("U+002F"), std::string::npos);
}

TEST(SafeNames, SanitizedFileNamesAreAlwaysValidNames) {
  EXPECT_EQ(SanitizeFileName("report.json"), "report.json");
  EXPECT_EQ(SanitizeFileName("../../etc/passwd"), "_.._.._etc_passwd");
  EXPECT_EQ(SanitizeFileName(".."), "_");
  EXPECT_EQ(SanitizeFileName("."), "_");
  EXPECT_EQ(SanitizeFileName(""), "_");
  EXPECT_EQ(SanitizeFileName(".hidden"), "_.hidden");
  EXPECT_EQ(SanitizeFileName("C:\\x<y>|z?*"), "C__x_y__z__");
  EXPECT_EQ(SanitizeFileName("Süd.ifc"), "Süd.ifc");
  EXPECT_EQ(SanitizeFileName("bad\xFF" "byte"), "bad_byte");
  EXPECT_EQ(SanitizeFileName("rtl\xE2\x80\xAEgnp.exe"), "rtl_gnp.exe");
  const std::string inputs[] = {"a\0b"s, std::string(1000, 'y'), "trailing dots...", "  spaced  ",
                                "\xE2\x82", "/", std::string(300, '\xE4')};
  for (const auto& in : inputs) {
    const std::string out = SanitizeFileName(in);
    EXPECT_TRUE(ValidateName(out, "n").ok()) << out;
    EXPECT_EQ(out.find('/'), std::string::npos);
  }
}

TEST(SafeNames, TokenSecretsAreLongAndDistinct) {
  const std::string a = NewApiTokenSecret();
  const std::string b = NewApiTokenSecret();
  EXPECT_EQ(a.size(), 4u + 64u);
  EXPECT_EQ(a.substr(0, 4), "abt_");
  EXPECT_NE(a, b);
}

TEST(SafeNames, ArtifactNamesArePortableFileNames) {
  for (const char* ok : {"report.json", "pipes.step", "dense-1_a.PLY", "a"}) {
    EXPECT_TRUE(ValidateArtifactName(ok, "artifact.name").ok()) << ok;
  }
  for (const char* bad : {"", ".hidden", "../x", "a/b", "a b", "caf\xc3\xa9.json", "a\\b"}) {
    auto st = ValidateArtifactName(bad, "artifact.name");
    ASSERT_FALSE(st.ok()) << bad;
    EXPECT_EQ(st.error().code, ErrorCode::kInvalidArgument);
    EXPECT_EQ(st.error().message.rfind("artifact.name", 0), 0u) << st.error().message;
  }
  EXPECT_FALSE(ValidateArtifactName(std::string(129, 'a'), "artifact.name").ok());
  EXPECT_TRUE(ValidateArtifactName(std::string(128, 'a'), "artifact.name").ok());
}

}  // namespace
}  // namespace asbuilt::storage
