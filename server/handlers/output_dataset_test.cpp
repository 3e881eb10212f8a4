#include "server/handlers/output_dataset.h"

#include <gtest/gtest.h>

#include "server/storage/safe_names.h"

namespace asbuilt::handlers {
namespace {

TEST(DerivedName, AppendsTheSuffix) {
  EXPECT_EQ(DerivedName("Scan 3", " (preprocessed)", "x"), "Scan 3 (preprocessed)");
}

TEST(DerivedName, CutsLongNamesAtACharacterBoundaryToFit) {
  const std::string suffix = " (preprocessed)";
  // 2-byte characters: a cut at an odd byte count would split one.
  std::string base;
  for (int i = 0; i < 200; ++i) base += "\xc3\xa9";  // é
  const std::string name = DerivedName(base, suffix, "fallback");
  EXPECT_LE(name.size(), storage::kMaxNameBytes);
  EXPECT_EQ(name.substr(name.size() - suffix.size()), suffix);
  EXPECT_EQ((name.size() - suffix.size()) % 2, 0u);  // whole characters only
  EXPECT_TRUE(storage::ValidateName(name, "name").ok());
  EXPECT_EQ(name.size(), storage::kMaxNameBytes);  // 240 bytes of base + 15

  // A 4-byte character straddling the limit goes entirely.
  std::string emoji(238, 'a');
  emoji += "\xf0\x9f\x8f\x97";  // U+1F3D7, bytes 238..241
  const std::string cut = DerivedName(emoji, suffix, "fallback");
  EXPECT_EQ(cut, std::string(238, 'a') + suffix);
}

TEST(DerivedName, DropsWhiteSpaceLeftAtTheCut) {
  std::string base(239, 'a');
  base += "  tail that will not fit";
  EXPECT_EQ(DerivedName(base, " (preprocessed)", "x"), std::string(239, 'a') + " (preprocessed)");
}

TEST(DerivedName, FallsBackWhenTheResultIsNoValidName) {
  EXPECT_EQ(DerivedName("", "", "cloud of job_1"), "cloud of job_1");
  EXPECT_EQ(DerivedName("bad/name", ".ply", "cloud.ply"), "cloud.ply");
  EXPECT_EQ(DerivedName("x", std::string(300, 's'), "short"), "short");
}

}  // namespace
}  // namespace asbuilt::handlers
