#include "clients/cli/resume_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/support/test_support.h"

namespace asbuilt::cli {
namespace {

const std::string kSha(64, 'a');

ResumeRecord Record() {
  ResumeRecord record;
  record.sha256 = kSha;
  record.upload_id = "up_0123";
  record.server = "localhost:50051";
  record.size = 5'000'000'000ull;  // above 32 bits
  record.kind = "point_cloud";
  record.name = "yard scan.ply";
  record.path = "/data/yard scan.ply";
  return record;
}

TEST(ResumeFile, SaveLoadRemove) {
  testing::TempDir dir;
  ResumeStore store(dir.path() / "nested" / "uploads");  // created on first save
  EXPECT_FALSE(store.Load(kSha).has_value());
  ASSERT_TRUE(store.Save(Record()).ok());
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "nested" / "uploads" / (kSha + ".json")));
  std::optional<ResumeRecord> loaded = store.Load(kSha);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->upload_id, "up_0123");
  EXPECT_EQ(loaded->server, "localhost:50051");
  EXPECT_EQ(loaded->size, 5'000'000'000ull);
  EXPECT_EQ(loaded->name, "yard scan.ply");
  store.Remove(kSha);
  EXPECT_FALSE(store.Load(kSha).has_value());
}

TEST(ResumeFile, CorruptOrForeignRecordsAreIgnored) {
  testing::TempDir dir;
  ResumeStore store(dir.path());
  for (const std::string& text : {std::string(""), std::string("{"), std::string("[]"), std::string(R"({"schema": "other"})"),
                                  std::string(R"({"schema": "asbuilt.cli.upload_resume.v1", "sha256": 5})"),
                                  ResumeRecordToJson(Record()).substr(0, 40)}) {
    testing::WriteFile(store.PathFor(kSha).string(), text);
    EXPECT_FALSE(store.Load(kSha).has_value()) << text;
  }
  // A record stored under another digest's name is not this file's.
  ResumeRecord other = Record();
  other.sha256 = std::string(64, 'b');
  testing::WriteFile(store.PathFor(kSha).string(), ResumeRecordToJson(other));
  EXPECT_FALSE(store.Load(kSha).has_value());
}

TEST(ResumeFile, OnlyWellFormedDigestsReachThePath) {
  testing::TempDir dir;
  ResumeStore store(dir.path());
  ResumeRecord record = Record();
  record.sha256 = "../../etc/passwd";
  EXPECT_FALSE(store.Save(record).ok());
  EXPECT_FALSE(store.Load("../x").has_value());
  store.Remove("../x");  // harmless
}

TEST(ResumeFile, DisabledStoreDoesNothing) {
  ResumeStore store{std::filesystem::path()};
  EXPECT_FALSE(store.enabled());
  EXPECT_TRUE(store.Save(Record()).ok());
  EXPECT_FALSE(store.Load(kSha).has_value());
}

TEST(ResumeFile, DefaultDirectoryFollowsXdgCacheHome) {
  const char* saved = std::getenv("XDG_CACHE_HOME");
  const std::string saved_value = saved ? saved : "";
  ::setenv("XDG_CACHE_HOME", "/tmp/cache-x", 1);
  EXPECT_EQ(DefaultResumeDirectory(), std::filesystem::path("/tmp/cache-x/asbuilt/uploads"));
  ::unsetenv("XDG_CACHE_HOME");
  if (const char* home = std::getenv("HOME"); home && *home) {
    EXPECT_EQ(DefaultResumeDirectory(), std::filesystem::path(home) / ".cache" / "asbuilt" / "uploads");
  }
  if (saved) ::setenv("XDG_CACHE_HOME", saved_value.c_str(), 1);
}

}  // namespace
}  // namespace asbuilt::cli
