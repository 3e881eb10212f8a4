#include "server/storage/data_directory.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "tests/support/test_support.h"

namespace asbuilt::storage {
namespace {

unsigned Mode(const std::filesystem::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777;
}

// Sets an environment variable for one scope and restores it after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) ::setenv(name, value, 1); else ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1); else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(DataDirectory, CreatesOwnerOnlyLayout) {
  testing::TempDir tmp;
  const auto root = tmp.path() / "nested" / "data";
  const mode_t old_umask = ::umask(0);  // a permissive umask must not widen our modes
  auto dir = DataDirectory::Open(root);
  ::umask(old_umask);
  ASSERT_TRUE(dir.ok()) << dir.error().ToString();
  EXPECT_EQ((*dir)->root(), root);
  for (const auto& p : {root, (*dir)->db_dir(), (*dir)->blobs_dir(), (*dir)->uploads_dir(), (*dir)->tmp_dir()}) {
    EXPECT_TRUE(std::filesystem::is_directory(p)) << p;
    EXPECT_EQ(Mode(p), 0700u) << p;
  }
  EXPECT_EQ(testing::ReadFile((root / "lock").string()), std::to_string(::getpid()) + "\n");
}

TEST(DataDirectory, SecondOpenFailsNamingHolderPidUntilReleased) {
  testing::TempDir tmp;
  auto first = DataDirectory::Open(tmp.path() / "d");
  ASSERT_TRUE(first.ok());
  auto second = DataDirectory::Open(tmp.path() / "d");
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(second.error().message.find("pid " + std::to_string(::getpid())), std::string::npos)
      << second.error().message;
  first->reset();
  auto third = DataDirectory::Open(tmp.path() / "d");
  EXPECT_TRUE(third.ok());
}

TEST(DataDirectory, LockOfAKilledProcessIsReleased) {
  testing::TempDir tmp;
  const auto root = tmp.path() / "d";
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto dir = DataDirectory::Open(root);
    const char byte = dir.ok() ? 'y' : 'n';
    (void)!::write(ready[1], &byte, 1);
    ::pause();
    ::_exit(0);
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ASSERT_EQ(byte, 'y');
  auto busy = DataDirectory::Open(root);
  ASSERT_FALSE(busy.ok());
  EXPECT_NE(busy.error().message.find("pid " + std::to_string(child)), std::string::npos) << busy.error().message;
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  auto after = DataDirectory::Open(root);
  EXPECT_TRUE(after.ok()) << after.error().ToString();
}

TEST(DataDirectory, TmpIsEmptiedOnOpenButBlobsAreKept) {
  testing::TempDir tmp;
  const auto root = tmp.path() / "d";
  { ASSERT_TRUE(DataDirectory::Open(root).ok()); }
  testing::WriteFile((root / "tmp" / "blob-123.partial").string(), "half");
  std::filesystem::create_directories(root / "tmp" / "sub");
  testing::WriteFile((root / "blobs" / "keep").string(), "kept");
  auto dir = DataDirectory::Open(root);
  ASSERT_TRUE(dir.ok());
  EXPECT_TRUE(std::filesystem::is_empty(root / "tmp"));
  EXPECT_TRUE(std::filesystem::exists(root / "blobs" / "keep"));
}

TEST(DataDirectory, RefusesAFileWhereTheDirectoryShouldBe) {
  testing::TempDir tmp;
  testing::WriteFile(tmp.File("file"), "x");
  auto dir = DataDirectory::Open(tmp.path() / "file");
  ASSERT_FALSE(dir.ok());
  EXPECT_EQ(dir.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_NE(dir.error().message.find("not a directory"), std::string::npos);
  EXPECT_EQ(DataDirectory::Open("").error().code, ErrorCode::kInvalidArgument);
}

TEST(DataDirectory, DefaultRootFollowsXdgThenHome) {
  {
    ScopedEnv xdg("XDG_DATA_HOME", "/srv/xdg");
    auto root = DataDirectory::DefaultRoot();
    ASSERT_TRUE(root.ok());
    EXPECT_EQ(*root, std::filesystem::path("/srv/xdg/asbuilt"));
  }
  {
    ScopedEnv xdg("XDG_DATA_HOME", "relative/ignored");
    ScopedEnv home("HOME", "/home/u");
    auto root = DataDirectory::DefaultRoot();
    ASSERT_TRUE(root.ok());
    EXPECT_EQ(*root, std::filesystem::path("/home/u/.local/share/asbuilt"));
  }
  {
    ScopedEnv xdg("XDG_DATA_HOME", nullptr);
    ScopedEnv home("HOME", nullptr);
    auto root = DataDirectory::DefaultRoot();
    ASSERT_FALSE(root.ok());
    EXPECT_EQ(root.error().code, ErrorCode::kNotFound);
  }
}

TEST(DataDirectory, FreeSpaceCheckHonoursTheReserve) {
  testing::TempDir tmp;
  auto probe = DataDirectory::Open(tmp.path() / "probe", {.min_free_bytes = 0});
  ASSERT_TRUE(probe.ok());
  auto available = (*probe)->AvailableBytes();
  ASSERT_TRUE(available.ok());
  ASSERT_GT(*available, 0u);
  EXPECT_TRUE((*probe)->CheckFreeSpace(1, "test").ok());
  auto too_big = (*probe)->CheckFreeSpace(*available + (uint64_t{1} << 40), "upload up_x");
  ASSERT_FALSE(too_big.ok());
  EXPECT_EQ(too_big.error().code, ErrorCode::kResourceExhausted);
  EXPECT_NE(too_big.error().message.find("upload up_x"), std::string::npos);
  probe->reset();

  // A reserve larger than the disk refuses even a one-byte write.
  auto strict = DataDirectory::Open(tmp.path() / "strict", {.min_free_bytes = *available + (uint64_t{1} << 40)});
  ASSERT_TRUE(strict.ok());
  EXPECT_EQ((*strict)->CheckFreeSpace(1, "blob").error().code, ErrorCode::kResourceExhausted);
}

}  // namespace
}  // namespace asbuilt::storage
